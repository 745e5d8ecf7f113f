// The WATCH request: what a client wants streamed, and the per-sample decision.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "ipc/messages.hpp"

namespace imud::ipc {

struct WatchSpec {
    bool enable = false;         ///< streaming on/off
    std::string device;          ///< only this device ("" = all devices)
    bool raw = false;            ///< IMU kind "raw"
    bool corrected = true;       ///< IMU kind "corrected" (gyro minus estimated bias)
    bool attitude = true;        ///< ATT
    bool bias = false;           ///< BIAS
    bool lin_acc = false;        ///< the corrected IMU line carries lin_acc_x..z
    double rate_hz = 0;          ///< at most this many samples/s per device; 0 = every sample
    std::uint32_t decimate = 1;  ///< every N-th sample (used when rate_hz == 0); >= 1
    /// Hold this client's lines up to this long and send them together [ms], 0..1000; 0 =
    /// each as soon as it is published. For the many clients that need no per-sample latency.
    double batch_ms = 0;
    /// Flags a dialect keeps for its WATCH reply and the server does not read (gpsd's "json",
    /// "nmea", ...: ipc/gpsd/gpsd_dialect.cpp).
    std::uint32_t dialect_flags = 0;

    /// Whether this client's lines include stream `s` (corrected with lin_acc is
    /// Stream::corrected_lin_acc, and then not Stream::corrected).
    bool has(Stream s) const;
    /// The streams as a bit set (Stream values or-ed).
    std::uint8_t stream_bits() const;
};

/// Applies WATCH arguments to `current` (gpsd semantics: keys not given keep their value) and
/// validates them: types, unknown keys, 0 < rate <= 1e6, 1 <= decimate <= 1e6, rate and
/// decimate exclusive (giving one clears the other), 0 <= batch_ms <= 1000, and the device against
/// `device_known` (when given). Returns the new spec or an error message naming the offending key.
std::variant<WatchSpec, std::string> apply_watch(
    const nlohmann::json& args, const WatchSpec& current,
    const std::function<bool(const std::string&)>& device_known = {});

/// The WATCH object in force, every key filled in (lin_acc only when true, batch_ms only when
/// set), as one line.
std::string encode_watch(const WatchSpec& w);

/// The decimation factor for a device running at `device_rate_hz` (<= 0: unknown → 1).
std::uint32_t decimation(const WatchSpec& w, double device_rate_hz);

/// Does this client want stream `s` of sample `seq` of `device`? Decimation keeps the samples
/// whose seq is a multiple of the factor, so every client with the same factor gets the same
/// samples and the server encodes each line once.
bool wants(const WatchSpec& w, Stream s, std::string_view device, std::uint64_t seq,
           double device_rate_hz);

}  // namespace imud::ipc
