#include "tools/imuctl/selftest_report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>

#include "tools/imuctl/commands.hpp"

namespace imuctl {
namespace {

constexpr double kStR2D = 180.0 / std::numbers::pi;
constexpr double kStNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kStG0 = 9.80665;
constexpr double kStNoiseFactor = 3;       // × the datasheet's typical noise density
constexpr double kStRateLimitPpm = 10000;  // ±1 %
constexpr double kStTempDriftLimitC = 2;
constexpr const char* kStAxes[] = {"x", "y", "z"};

std::string st_num(double v, int digits = 4) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

// Per-sample white-noise σ from successive differences (var(Δ) = 2σ²), so a slow drift of the
// bias or the temperature does not count as noise.
double st_diff_sigma(const std::vector<double>& x) {
    if (x.size() < 3) return kStNan;
    double sum = 0;
    for (std::size_t i = 1; i < x.size(); ++i) sum += (x[i] - x[i - 1]) * (x[i] - x[i - 1]);
    return std::sqrt(sum / static_cast<double>(x.size() - 1) / 2);
}

// Least-squares slope of y over x.
double st_slope(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        mx += x[i];
        my += y[i];
    }
    mx /= n;
    my /= n;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    return sxx > 0 ? sxy / sxx : kStNan;
}

SelftestLine st_line(bool ok, std::string text) {
    return {ok ? SelftestLine::pass : SelftestLine::fail, std::move(text)};
}

const char* st_kind(SelftestLine::Kind k) {
    return k == SelftestLine::pass ? "PASS" : k == SelftestLine::fail ? "FAIL" : "SKIP";
}

bool st_no_self_test(const std::string& why) {
    return why.find("no chip self-test") != std::string::npos;
}

SelftestLine st_chip_line(const SelftestChip& chip) {
    if (!chip.reply) {
        if (st_no_self_test(chip.not_run) && !chip.refused)
            return {SelftestLine::skip, "chip self-test: not available (" + chip.not_run + ")"};
        return {SelftestLine::fail, "chip self-test: not run: " + chip.not_run};
    }
    const auto& r = *chip.reply;
    std::string failed;
    std::size_t n = 0;
    for (const auto& c : r.value("checks", nlohmann::json::array())) {
        ++n;
        if (!c.value("passed", false)) failed += " " + c.value("name", std::string("?"));
    }
    const std::string what = "chip self-test (" + r.value("chip", std::string("?")) + ")";
    if (r.value("passed", false))
        return st_line(true,
                       what + ": " + std::to_string(n) + " checks within the datasheet limits");
    return st_line(false, what + ": outside the datasheet limits:" + failed);
}

SelftestLine st_noise_line(const char* sensor, const imud::Vec3d& nd, double typical, double factor,
                           const char* unit, const char* source) {
    std::string fig;
    double worst = 0;
    for (std::size_t i = 0; i < 3; ++i) {
        fig += std::string(i ? ", " : "") + kStAxes[i] + " " + st_num(nd[i] * factor, 3);
        worst = std::max(worst, nd[i]);
    }
    std::string text = std::string(sensor) + " noise density " + fig + " " + unit;
    if (typical <= 0) return {SelftestLine::skip, text + " (no datasheet figure for this model)"};
    text += " (limit " + st_num(kStNoiseFactor * typical * factor, 3) + ": 3 × the typical " +
            st_num(typical * factor, 3) + ", " + source + ")";
    return st_line(std::isfinite(worst) && worst <= kStNoiseFactor * typical, text);
}

}  // namespace

bool selftest_loss_counter(const std::string& name) {
    static const char* const loss[] = {"fifo_overflows",   "overflows",  "bus_errors",
                                       "frames_bad",       "lines_bad",  "invalid_packets",
                                       "fifo_bad_headers", "reconnects", "overruns"};
    for (const char* l : loss)
        if (name == l) return true;
    return false;
}

std::optional<NoiseTypical> typical_noise(const std::string& driver, const std::string& model) {
    constexpr double d2r = 1 / kStR2D, ug = 1e-6 * kStG0;
    struct Row {
        const char* model;
        NoiseTypical t;
    };
    static const Row rows[] = {
        {"mpu6050", {0.005 * d2r, 400 * ug, "MPU-6050 product spec"}},
        {"mpu6500", {0.01 * d2r, 300 * ug, "MPU-6500 product spec"}},
        {"mpu9250", {0.01 * d2r, 300 * ug, "MPU-9250 product spec"}},
        {"mpu9255", {0.01 * d2r, 300 * ug, "MPU-9250 product spec"}},
        {"icm20948", {0.015 * d2r, 230 * ug, "ICM-20948 datasheet"}},
        {"icm42688", {0.0028 * d2r, 70 * ug, "ICM-42688-P datasheet"}},
    };
    if (driver == "sim") return NoiseTypical{0.01 * d2r, 300 * ug, "the sim's defaults"};
    for (const auto& r : rows)
        if (model == r.model) return r.t;
    return std::nullopt;
}

SelftestFigures selftest_figures(const SelftestCapture& cap, double nominal_hz) {
    SelftestFigures f;
    std::vector<imud::Sample> s;
    std::vector<double> host, seq;
    for (std::size_t i = 0; i < cap.samples.size(); ++i) {
        const auto& x = cap.samples[i];
        if (!x.has(imud::kHasGyr) || !x.has(imud::kHasAcc)) continue;
        s.push_back(x);
        host.push_back(static_cast<double>(cap.host_ns[i] - cap.host_ns.front()) * 1e-9);
        seq.push_back(static_cast<double>(x.seq - cap.samples.front().seq));
    }
    f.n = s.size();
    imud::est::AllanParams ap;
    if (f.n < ap.min_samples)
        throw Failure(kInputError, "the capture holds " + std::to_string(f.n) +
                                       " gyro+accel samples; at least " +
                                       std::to_string(ap.min_samples) + " are needed (--seconds)");
    std::vector<std::int64_t> t(f.n);
    for (std::size_t i = 0; i < f.n; ++i) t[i] = s[i].t_ns;
    const auto interval = imud::est::fixed_sample_interval(t);
    f.dt_s = interval.error.empty()
                 ? interval.dt_s
                 : static_cast<double>(t.back() - t.front()) * 1e-9 / static_cast<double>(f.n - 1);
    std::vector<double> v(f.n);
    for (std::size_t a = 0; a < 3; ++a) {
        for (std::size_t i = 0; i < f.n; ++i) v[i] = s[i].gyr[a];
        f.gyro_nd[a] = st_diff_sigma(v) * std::sqrt(f.dt_s);
        if (interval.error.empty()) {
            f.allan.push_back(imud::est::allan_deviation(v, f.dt_s));
            f.allan_noise.push_back(imud::est::allan_noise_terms(f.allan.back()));
        }
        for (std::size_t i = 0; i < f.n; ++i) v[i] = s[i].acc[a];
        f.accel_nd[a] = st_diff_sigma(v) * std::sqrt(f.dt_s);
    }
    // The host clock: the slope of arrival time over seq averages out the delivery jitter.
    const double period = st_slope(seq, host);
    f.host_rate_hz = period > 0 ? 1 / period : kStNan;
    f.stamp_rate_hz = seq.back() / (static_cast<double>(t.back() - t.front()) * 1e-9);
    f.rate_ppm = nominal_hz > 0 ? (f.host_rate_hz / nominal_hz - 1) * 1e6 : kStNan;
    f.seq_gaps = static_cast<std::uint64_t>(seq.back()) + 1 - f.n;
    std::vector<double> tt, temp;
    for (std::size_t i = 0; i < f.n; ++i)
        if (s[i].has(imud::kHasTemp)) {
            tt.push_back(host[i]);
            temp.push_back(s[i].temp_c);
        }
    f.has_temp = temp.size() >= 2;
    if (f.has_temp) {
        double sum = 0;
        for (double x : temp) sum += x;
        f.temp_mean_c = sum / static_cast<double>(temp.size());
        f.temp_drift_c = st_slope(tt, temp) * (tt.back() - tt.front());
    }
    return f;
}

std::vector<SelftestLine> selftest_lines(const SelftestDevice& dev, const SelftestChip& chip,
                                         const SelftestFigures& f) {
    std::vector<SelftestLine> out{st_chip_line(chip)};
    const auto typ = typical_noise(dev.driver, dev.model);
    const char* src = typ ? typ->source : "";
    out.push_back(st_noise_line("gyro", f.gyro_nd, typ ? typ->gyro : 0, kStR2D, "deg/s/√Hz", src));
    out.push_back(
        st_noise_line("accel", f.accel_nd, typ ? typ->accel : 0, 1e6 / kStG0, "µg/√Hz", src));
    const std::string rate = "sample rate " + st_num(f.host_rate_hz, 8) + " Hz against the host " +
                             "clock, nominal " + st_num(dev.rate_hz, 8) +
                             " Hz: " + st_num(f.rate_ppm, 4) + " ppm (limit ±10000 ppm = ±1 %)";
    out.push_back(
        st_line(std::isfinite(f.rate_ppm) && std::abs(f.rate_ppm) <= kStRateLimitPpm, rate));
    std::string lost;
    for (const auto& [name, n] : dev.grown)
        if (selftest_loss_counter(name)) lost += ", " + name + " +" + std::to_string(n);
    out.push_back(st_line(dev.dropped == 0 && dev.rejected == 0 && lost.empty(),
                          "dropped " + std::to_string(dev.dropped) + ", rejected " +
                              std::to_string(dev.rejected) + " samples" + lost +
                              " during the capture (limit 0)"));
    if (!f.has_temp) {
        out.push_back({SelftestLine::skip, "temperature: the device reports none"});
    } else {
        out.push_back(st_line(std::abs(f.temp_drift_c) <= kStTempDriftLimitC,
                              "temperature " + st_num(f.temp_mean_c, 4) + " °C, drift " +
                                  st_num(f.temp_drift_c, 3) +
                                  " °C over the capture (limit ±2 °C)"));
    }
    return out;
}

std::string selftest_allan_csv(const SelftestFigures& f) {
    std::ostringstream o;
    o << std::setprecision(9) << "tau_s";
    for (std::size_t a = 0; a < f.allan.size(); ++a) o << ",adev_" << kStAxes[a] << "_deg_s";
    o << "\n";
    if (f.allan.empty()) return o.str();
    for (std::size_t i = 0; i < f.allan[0].size(); ++i) {
        o << f.allan[0][i].tau_s;
        for (const auto& c : f.allan) o << "," << c[i].adev * kStR2D;
        o << "\n";
    }
    return o.str();
}

std::string selftest_markdown(const SelftestDevice& dev, const SelftestChip& chip,
                              const SelftestCapture& cap, const SelftestFigures& f,
                              const std::vector<SelftestLine>& lines, const std::string& plot,
                              const std::string& plot_note) {
    std::ostringstream o;
    const bool failed = std::any_of(lines.begin(), lines.end(),
                                    [](const auto& l) { return l.kind == SelftestLine::fail; });
    o << "# imud self-test: " << dev.name << "\n\n"
      << "**" << (failed ? "FAIL" : "PASS") << "** — " << dev.driver
      << (dev.model.empty() ? "" : ", " + dev.model) << ", `" << dev.uri << "`; a still capture of "
      << st_num(cap.seconds, 4) << " s, " << f.n << " samples.\n\n";
    for (const auto& l : lines) o << "- " << st_kind(l.kind) << " " << l.text << "\n";

    o << "\n## Chip self-test\n\n";
    if (!chip.reply) {
        o << (chip.not_run.empty() ? "Not run." : chip.not_run) << "\n";
    } else {
        o << chip.reply->value("method", std::string()) << "\n\n"
          << "| check | value | low | high | unit | result |\n|---|---|---|---|---|---|\n";
        for (const auto& c : chip.reply->value("checks", nlohmann::json::array()))
            o << "| " << c.value("name", "") << " | " << st_num(c.value("value", kStNan)) << " | "
              << st_num(c.value("low", kStNan)) << " | "
              << (c.contains("high") ? st_num(c.value("high", kStNan)) : std::string("—")) << " | "
              << c.value("unit", "") << " | " << (c.value("passed", false) ? "pass" : "FAIL")
              << " |\n";
    }

    o << "\n## Noise density\n\nWhite noise from successive differences (σ = rms(Δ)/√2), times "
         "√Δt: for white noise the same as the Allan N.\n\n"
      << "| axis | gyro [deg/s/√Hz] | accel [µg/√Hz] |\n|---|---|---|\n";
    for (std::size_t a = 0; a < 3; ++a)
        o << "| " << kStAxes[a] << " | " << st_num(f.gyro_nd[a] * kStR2D) << " | "
          << st_num(f.accel_nd[a] * 1e6 / kStG0) << " |\n";

    o << "\n## Allan deviation (gyro)\n\n";
    if (f.allan.empty()) {
        o << "Not computed: the stamps are not evenly spaced (a gap or jitter).\n";
    } else {
        o << "| axis | N [deg/√h] | B [deg/h] | at τ [s] |\n|---|---|---|---|\n";
        for (std::size_t a = 0; a < f.allan_noise.size(); ++a) {
            const auto& t = f.allan_noise[a];
            o << "| " << kStAxes[a] << " | " << st_num(t.arw * kStR2D * 60) << " | "
              << (t.bias_is_upper_bound ? "< " : "") << st_num(t.bias_instability * kStR2D * 3600)
              << " | " << st_num(t.bias_tau_s) << " |\n";
        }
        o << "\nN: the −1/2 line at τ = 1 s (angle random walk); B: the curve's minimum / 0.664 "
             "(bias instability; '<': the curve still falls at the longest τ).\n\n";
        if (!plot.empty())
            o << "![Allan deviation](" << plot << ")\n";
        else
            o << "No plot: " << plot_note << "\n";
    }

    o << "\n## Sample rate\n\n"
      << "| nominal [Hz] | host clock [Hz] | error [ppm] | device stamps [Hz] "
         "|\n|---|---|---|---|\n"
      << "| " << st_num(dev.rate_hz, 8) << " | " << st_num(f.host_rate_hz, 8) << " | "
      << st_num(f.rate_ppm, 4) << " | " << st_num(f.stamp_rate_hz, 8) << " |\n\n"
      << "Host clock: the least-squares slope of the arrival time (CLOCK_MONOTONIC) over seq.\n";

    o << "\n## Counts\n\n| samples | seq gaps | dropped | rejected | lost by this client |\n"
      << "|---|---|---|---|---|\n| " << f.n << " | " << f.seq_gaps << " | " << dev.dropped << " | "
      << dev.rejected << " | " << cap.lost_lines << " |\n";
    if (!dev.grown.empty()) {
        o << "\nDevice counters that grew during the capture:";
        for (const auto& [name, n] : dev.grown) o << " " << name << " +" << n;
        o << ".\n";
    }

    o << "\n## Temperature\n\n";
    if (f.has_temp)
        o << "Mean " << st_num(f.temp_mean_c, 4) << " °C, drift " << st_num(f.temp_drift_c, 3)
          << " °C over the capture (least-squares line).\n";
    else
        o << "The device reports no temperature.\n";

    o << "\n## Thresholds\n\n"
      << "- chip self-test: the chip's datasheet procedure and limits (docs/chips.md);\n"
      << "- noise density: ≤ 3 × the datasheet's typical value where the model is known;\n"
      << "- sample rate: within ±1 % of the nominal rate (the parts' oscillator tolerance);\n"
      << "- dropped / rejected: none during the capture;\n"
      << "- temperature: drift within ±2 °C (the figures assume a steady die).\n";
    return o.str();
}

}  // namespace imuctl
