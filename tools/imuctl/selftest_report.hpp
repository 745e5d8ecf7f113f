// imuctl selftest, the offline half: from a still capture of raw samples (with their host
// receive times) and the daemon's facts about the device, the passive checks — noise density,
// Allan deviation, sample-rate accuracy against the host clock, dropped/rejected counts,
// temperature — and the chip's own self-test reply, as PASS / FAIL lines and a Markdown report.
// Pure: no socket, clock or file (selftest_cmd.cpp does those).
//
// Thresholds (documented in imuctl(1)):
//   noise density ≤ 3 × the datasheet's typical value, per axis, where the model is known
//     (kNoiseTable below); other models: the figure only;
//   sample rate within ±1 % of the nominal one (10 000 ppm: the InvenSense and ST parts'
//     internal-oscillator tolerance is of that order; a worse one means a wrong ODR setting or
//     lost samples);
//   no dropped and no rejected samples during the capture, and no growth of the backend's
//     loss counters (fifo_overflows, bus_errors, frames_bad, ...: selftest_loss_counter);
//   temperature drift ≤ 2 °C over the capture (a still capture's noise and bias figures assume
//     a steady die).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "devices/sample.hpp"
#include "estimator/allan.hpp"

namespace imuctl {

/// What the daemon says about the device (?DEVICES), before and after the capture.
struct SelftestDevice {
    std::string name, driver, model, uri;
    double rate_hz = 0;                       ///< nominal
    std::uint64_t dropped = 0, rejected = 0;  ///< during the capture (after − before)
    /// The backend's counters (?DEVICES "stats") that grew during the capture, by how much.
    std::map<std::string, std::uint64_t> grown;
};

/// Counters of the backends that mean lost or broken data (a FIFO overflow loses samples
/// before they are stamped): any growth fails the dropped/rejected check.
bool selftest_loss_counter(const std::string& name);

/// The still capture: raw samples in arrival order with the host's CLOCK_MONOTONIC at arrival.
struct SelftestCapture {
    std::vector<imud::Sample> samples;
    std::vector<std::int64_t> host_ns;
    std::uint64_t lost_lines = 0;  ///< OVERFLOW: lines the daemon dropped for this client
    double seconds = 0;            ///< asked for
};

/// The chip self-test: its SELFTEST reply, or why there is none.
struct SelftestChip {
    std::optional<nlohmann::json> reply;  ///< the SELFTEST object
    std::string not_run;                  ///< the daemon's ERROR text when it did not run
    bool refused = false;  ///< it could have run but was refused (permission): counts as a FAIL
};

/// One PASS / FAIL / SKIP line of the report.
struct SelftestLine {
    enum Kind { pass, fail, skip } kind = skip;
    std::string text;
};

struct SelftestFigures {
    std::size_t n = 0;
    double dt_s = 0;                    ///< median sample interval of the stamps
    imud::Vec3d gyro_nd{}, accel_nd{};  ///< [rad/s/√Hz], [m/s²/√Hz]
    std::vector<std::vector<imud::est::AllanPoint>> allan;  ///< gyro x, y, z
    std::vector<imud::est::AllanNoise> allan_noise;
    double host_rate_hz = 0, stamp_rate_hz = 0;  ///< measured against the host clock / stamps
    double rate_ppm = 0;                         ///< host rate vs nominal
    std::uint64_t seq_gaps = 0;                  ///< samples missing from the seq run
    bool has_temp = false;
    double temp_mean_c = 0, temp_drift_c = 0;  ///< mean; fitted change over the capture
};

/// The typical noise densities of a model's datasheet [rad/s/√Hz, m/s²/√Hz] and the source;
/// nullopt when unknown.
struct NoiseTypical {
    double gyro, accel;
    const char* source;
};
std::optional<NoiseTypical> typical_noise(const std::string& driver, const std::string& model);

/// The figures of a capture; throws imuctl::Failure when it is too short or unusable.
SelftestFigures selftest_figures(const SelftestCapture& cap, double nominal_hz);

/// The PASS / FAIL / SKIP lines, chip self-test first.
std::vector<SelftestLine> selftest_lines(const SelftestDevice& dev, const SelftestChip& chip,
                                         const SelftestFigures& f);

/// The report (Markdown): the lines first, then the figures; `plot` is the PNG's file name
/// ("" = none, with `plot_note` saying why).
std::string selftest_markdown(const SelftestDevice& dev, const SelftestChip& chip,
                              const SelftestCapture& cap, const SelftestFigures& f,
                              const std::vector<SelftestLine>& lines, const std::string& plot,
                              const std::string& plot_note);

/// The Allan curves as the CSV tools/allan_plot.py reads (tau_s, adev_<axis>_deg_s).
std::string selftest_allan_csv(const SelftestFigures& f);

}  // namespace imuctl
