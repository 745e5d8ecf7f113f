// WATCH: merging the request into the client's spec, and the per-sample decision.
#include "ipc/watch.hpp"

#include <cmath>

namespace imud::ipc {
namespace {

constexpr double kMinRate = 1e-3;  // one line per ~17 min; below it the echo would read 0
constexpr double kMaxRate = 1e6;
constexpr double kMaxDecimate = 1e6;
constexpr double kMaxBatchMs = 1000;  // longer would look like a stalled daemon

// The numeric value of j if it is a JSON number (not a string "10", not a bool).
std::optional<double> as_number(const nlohmann::json& j) {
    if (!j.is_number()) return std::nullopt;
    return j.get<double>();
}

}  // namespace

bool WatchSpec::has(Stream s) const {
    switch (s) {
        case Stream::raw: return raw;
        case Stream::corrected: return corrected && !lin_acc;
        case Stream::corrected_lin_acc: return corrected && lin_acc;
        case Stream::attitude: return attitude;
        case Stream::bias: return bias;
    }
    return false;
}

std::uint8_t WatchSpec::stream_bits() const {
    std::uint8_t bits = 0;
    for (Stream s : kAllStreams) {
        if (has(s)) bits = static_cast<std::uint8_t>(bits | static_cast<std::uint8_t>(s));
    }
    return bits;
}

std::variant<WatchSpec, std::string> apply_watch(
    const nlohmann::json& args, const WatchSpec& current,
    const std::function<bool(const std::string&)>& device_known) {
    if (!args.is_object()) return std::string("the argument of ?WATCH must be a JSON object");
    WatchSpec w = current;
    if (args.contains("rate") && args.contains("decimate")) {
        return std::string("WATCH: give either \"rate\" or \"decimate\", not both");
    }
    for (const auto& [key, value] : args.items()) {
        bool* flag = nullptr;
        if (key == "enable")
            flag = &w.enable;
        else if (key == "raw")
            flag = &w.raw;
        else if (key == "corrected")
            flag = &w.corrected;
        else if (key == "attitude")
            flag = &w.attitude;
        else if (key == "bias")
            flag = &w.bias;
        else if (key == "lin_acc")
            flag = &w.lin_acc;
        if (flag != nullptr) {
            if (!value.is_boolean()) {
                return "WATCH: \"" + key + "\" must be true or false, got " + value.dump();
            }
            *flag = value.get<bool>();
        } else if (key == "device") {
            if (!value.is_string())
                return "WATCH: \"device\" must be a string, got " + value.dump();
            w.device = value.get<std::string>();
        } else if (key == "rate") {
            const auto r = as_number(value);
            if (!r || !(*r >= kMinRate) || *r > kMaxRate) {
                return "WATCH: \"rate\" must be a number of Hz in [0.001, 1e6], got " +
                       value.dump();
            }
            w.rate_hz = *r;
            w.decimate = 1;
        } else if (key == "decimate") {
            const auto d = as_number(value);
            if (!d || *d != std::floor(*d) || *d < 1 || *d > kMaxDecimate) {
                return "WATCH: \"decimate\" must be an integer in [1, 1000000], got " +
                       value.dump();
            }
            w.decimate = static_cast<std::uint32_t>(*d);
            w.rate_hz = 0;
        } else if (key == "batch_ms") {
            const auto b = as_number(value);
            if (!b || !(*b >= 0) || *b > kMaxBatchMs)
                return "WATCH: \"batch_ms\" must be a number of ms in [0, 1000], got " +
                       value.dump();
            w.batch_ms = *b;
        } else if (key == "class") {
            // gpsd clients echo the WATCH object back with its class; accept that one value.
            if (value != "WATCH") return "WATCH: \"class\" must be \"WATCH\" if given";
        } else {
            return "WATCH: unknown key \"" + key +
                   "\" (known: enable, device, raw, corrected, attitude, bias, lin_acc, rate, "
                   "decimate, batch_ms)";
        }
    }
    if (!w.device.empty() && device_known && !device_known(w.device)) {
        return "WATCH: no device \"" + w.device + "\" (see ?DEVICES)";
    }
    return w;
}

std::string encode_watch(const WatchSpec& w) {
    std::string out = "{\"class\":\"WATCH\",\"enable\":";
    out += w.enable ? "true" : "false";
    if (!w.device.empty()) {
        out += ",\"device\":";
        append_json_string(out, w.device);
    }
    // The flags as given (has() folds lin_acc into which corrected line is sent).
    for (const auto& [key, on] : {std::pair{"raw", w.raw}, std::pair{"corrected", w.corrected},
                                  std::pair{"attitude", w.attitude}, std::pair{"bias", w.bias}}) {
        out += ",\"";
        out += key;
        out += "\":";
        out += on ? "true" : "false";
    }
    // Only when on: the reply stays as it was for every client that does not use it.
    if (w.lin_acc) out += ",\"lin_acc\":true";
    if (w.rate_hz > 0) {
        out += ",\"rate\":";
        append_json_number(out, w.rate_hz);
    } else {
        out += ",\"decimate\":" + std::to_string(w.decimate);
    }
    if (w.batch_ms > 0) {
        out += ",\"batch_ms\":";
        append_json_number(out, w.batch_ms);
    }
    out += "}\n";
    return out;
}

std::uint32_t decimation(const WatchSpec& w, double device_rate_hz) {
    if (w.rate_hz <= 0) return w.decimate < 1 ? 1 : w.decimate;
    if (!(device_rate_hz > w.rate_hz)) return 1;
    // The smallest N with device_rate / N <= rate; the tolerance keeps 1000 Hz / 100 Hz at 10
    // despite rounding in the division.
    const double n = std::ceil(device_rate_hz / w.rate_hz - 1e-9);
    return n >= kMaxDecimate ? static_cast<std::uint32_t>(kMaxDecimate)
                             : static_cast<std::uint32_t>(n);
}

bool wants(const WatchSpec& w, Stream s, std::string_view device, std::uint64_t seq,
           double device_rate_hz) {
    if (!w.enable || !w.has(s)) return false;
    if (!w.device.empty() && w.device != device) return false;
    const std::uint32_t n = decimation(w, device_rate_hz);
    return n <= 1 || seq % n == 0;
}

}  // namespace imud::ipc
