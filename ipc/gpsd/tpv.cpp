#include "ipc/gpsd/tpv.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace imud::ipc {

namespace {

// A finite number under `key`, else nothing (missing, a string, null).
std::optional<double> number_at(const nlohmann::json& j, const char* key) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number()) return std::nullopt;
    const double v = it->get<double>();
    if (!std::isfinite(v)) return std::nullopt;
    return v;
}

}  // namespace

std::optional<GpsFix> parse_tpv(std::string_view line) {
    // Parsed without exceptions: a number beyond double is a parse error, not a throw.
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object()) return std::nullopt;
    const auto cls = j.find("class");
    if (cls == j.end() || !cls->is_string() || cls->get_ref<const std::string&>() != "TPV")
        return std::nullopt;
    const auto mode = j.find("mode");
    if (mode == j.end() || !mode->is_number_integer()) return std::nullopt;
    const std::int64_t m = mode->get<std::int64_t>();
    if (m != 2 && m != 3) return std::nullopt;
    GpsFix f;
    f.mode = static_cast<int>(m);
    const auto lat = number_at(j, "lat"), lon = number_at(j, "lon");
    if (!lat || !lon || std::fabs(*lat) > 90 || *lon < -180 || *lon > 360) return std::nullopt;
    f.lat_deg = *lat;
    f.lon_deg = *lon;
    // gpsd ≥ 3.20 sends altHAE (above the ellipsoid, what the WMM takes); older ones alt.
    std::optional<double> h;
    if (f.mode == 3) {
        h = number_at(j, "altHAE");
        if (!h) h = number_at(j, "alt");
    }
    if (h && std::fabs(*h) < 1e6) f.height_m = *h;
    return f;
}

}  // namespace imud::ipc
