#include "ipc/gpsd/gpsd_dialect.hpp"

#include <cmath>
#include <set>

#include "ipc/iso_time.hpp"

namespace imud::ipc::gpsd {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// gpsd's WATCH booleans and where they live in WatchSpec::dialect_flags; "raw" (0..2) takes
// the two bits above them.
struct Flag {
    const char* name;
    std::uint32_t bit;
};
constexpr Flag kFlags[] = {{"json", 1},   {"nmea", 2},     {"scaled", 4},
                           {"timing", 8}, {"split24", 16}, {"pps", 32}};
constexpr int kRawShift = 6;
constexpr std::uint32_t kRawMask = 3u << kRawShift;

// v to `per_unit` steps; the division (not a product with 1e4) gives the double nearest to the
// decimal, which prints short ("-0.2221", not "-0.22210000000000002").
double round_to(double v, double per_unit) { return std::round(v * per_unit) / per_unit; }
double deg(double rad) { return round_to(rad * kRadToDeg, 1e4); }

// Applies one WATCH key; an error message, or "" when it was fine.
std::string apply_key(const std::string& key, const nlohmann::json& v, WatchSpec& w) {
    for (const Flag& f : kFlags) {
        if (key != f.name) continue;
        if (!v.is_boolean()) return std::string("WATCH ") + f.name + " must be true or false";
        w.dialect_flags = v.get<bool>() ? (w.dialect_flags | f.bit) : (w.dialect_flags & ~f.bit);
        return {};
    }
    if (key == "enable") {
        if (!v.is_boolean()) return "WATCH enable must be true or false";
        w.enable = v.get<bool>();
    } else if (key == "raw") {
        if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > 2)
            return "WATCH raw must be 0, 1 or 2";
        w.dialect_flags = (w.dialect_flags & ~kRawMask) |
                          (static_cast<std::uint32_t>(v.get<std::int64_t>()) << kRawShift);
    } else if (key == "device") {
        if (!v.is_string()) return "WATCH device must be a string";
        w.device = v.get<std::string>();
    } else if (key == "remote") {
        if (!v.is_string()) return "WATCH remote must be a string";  // gpsd's; nothing to do
    } else if (key == "rate") {  // imud's own: ATT objects per second and device
        if (!v.is_number() || !(v.get<double>() > 0 && v.get<double>() <= 1e6))
            return "WATCH rate must be a number in (0, 1e6] (per second)";
        w.rate_hz = v.get<double>();
    } else {
        return "WATCH: unknown attribute '" + key + "'";
    }
    return {};
}

}  // namespace

std::string gpsd_line(const nlohmann::ordered_json& j) {
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\r\n";
}

std::string iso8601_utc(std::int64_t realtime_ns) { return iso8601(realtime_ns, 3, true); }

// gpsd 3.22's ATT, in the order of its own output: libgps's C parser stops at the first
// attribute it does not know, so imud's additions (gyro_z, mheading) come last.
nlohmann::ordered_json att_object(const SampleReport& r) {
    nlohmann::ordered_json j;
    j["class"] = "ATT";
    j["device"] = r.device;
    // The sample's own wall-clock time (gpsd's is optional: left out while it is unknown).
    if (r.realtime_ns != 0) j["time"] = iso8601_utc(r.realtime_ns);
    // gpsd's heading is from true north: sent only while referenced with a known declination;
    // the magnetic one goes as mheading (gpsd 3.23's name) whenever it is referenced.
    if (r.heading_ref == HeadingRef::true_north) j["heading"] = deg(r.heading);
    if (r.heading_referenced()) j["mag_st"] = "N";
    j["pitch"] = deg(r.pitch);
    j["roll"] = deg(r.roll);
    if (r.has_mag) {
        j["mag_len"] = round_to(std::hypot(r.mag[0], r.mag[1], r.mag[2]), 1e3);
        j["mag_x"] = round_to(r.mag[0], 1e3);
        j["mag_y"] = round_to(r.mag[1], 1e3);
        j["mag_z"] = round_to(r.mag[2], 1e3);
    }
    j["acc_len"] = round_to(std::hypot(r.acc[0], r.acc[1], r.acc[2]), 1e4);
    j["acc_x"] = round_to(r.acc[0], 1e4);
    j["acc_y"] = round_to(r.acc[1], 1e4);
    j["acc_z"] = round_to(r.acc[2], 1e4);
    j["gyro_x"] = deg(r.gyro_corrected[0]);
    j["gyro_y"] = deg(r.gyro_corrected[1]);
    if (r.has_temp && std::isfinite(r.temp_c)) j["temp"] = round_to(r.temp_c, 100);
    j["gyro_z"] = deg(r.gyro_corrected[2]);
    if (r.heading_referenced()) j["mheading"] = deg(r.mag_heading);
    return j;
}

std::string GpsdDialect::version() const {
    nlohmann::ordered_json j;
    j["class"] = "VERSION";
    j["release"] = std::string(release());
    j["rev"] = "imud " + std::string(revision());
    j["proto_major"] = kProtoMajor;
    j["proto_minor"] = kProtoMinor;
    return gpsd_line(j);
}

std::string GpsdDialect::error(std::string_view message) const {
    nlohmann::ordered_json j;
    j["class"] = "ERROR";
    j["message"] = std::string(message);
    return gpsd_line(j);
}

std::string GpsdDialect::overflow(std::string_view, std::uint64_t) const {
    return {};  // gpsd has no such report: a slow client just misses ATT objects
}

std::variant<WatchSpec, std::string> GpsdDialect::watch(
    const nlohmann::json& args, const WatchSpec& current,
    const std::function<bool(const std::string&)>& device_known) const {
    if (!args.is_object()) return std::string("WATCH takes an object");
    WatchSpec w = current;
    for (const auto& [key, value] : args.items())
        if (auto err = apply_key(key, value, w); !err.empty()) return err;
    if (!w.device.empty() && device_known && !device_known(w.device))
        return "WATCH: no device '" + w.device + "'";
    w.raw = w.corrected = w.bias = false;
    w.attitude = true;
    if (!args.contains("rate") && w.rate_hz <= 0) w.rate_hz = default_rate_hz_;
    w.decimate = 1;
    return w;
}

std::string GpsdDialect::watch_reply(const WatchSpec& w, const std::string& devices_line) const {
    nlohmann::ordered_json j;
    j["class"] = "WATCH";
    j["enable"] = w.enable;
    for (const Flag& f : kFlags) j[f.name] = (w.dialect_flags & f.bit) != 0;
    j["raw"] = (w.dialect_flags & kRawMask) >> kRawShift;
    if (!w.device.empty()) j["device"] = w.device;
    j["rate"] = w.rate_hz;
    // gpsd answers a WATCH with DEVICES first, then the WATCH in force.
    return devices_line + gpsd_line(j);
}

void GpsdDialect::encode(std::string& out, const SampleReport& r, Stream s) const {
    if (s != Stream::attitude) return;
    out += gpsd_line(att_object(r));
}

}  // namespace imud::ipc::gpsd
