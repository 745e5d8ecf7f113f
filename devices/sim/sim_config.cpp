// The `sim:` URI keys → SimConfig. Angles and rates are in degrees at this edge (people think
// in deg/s), SI inside. Keys are documented in docs/devices.md.
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "devices/sim/sim_model.hpp"
#include "devices/uri.hpp"

namespace imud {
namespace {

// "x,y,z" with three finite numbers.
Vec3d get_vec3(const DeviceUri& uri, const std::string& key, const Vec3d& def, double scale) {
    if (!uri.has(key)) return def;
    const std::string s = uri.get(key, "");
    Vec3d v{};
    const char* p = s.data();
    const char* end = s.data() + s.size();
    for (int i = 0; i < 3; ++i) {
        const auto [q, ec] = std::from_chars(p, end, v[i]);
        const bool sep_ok = i < 2 ? (q != end && *q == ',') : q == end;
        if (ec != std::errc() || !sep_ok || !std::isfinite(v[i]))
            throw uri.error(key + ": expected three numbers 'x,y,z', got '" + s + "'");
        v[i] *= scale;
        p = q + 1;
    }
    return v;
}

}  // namespace

SimConfig SimConfig::from_uri(const DeviceUri& uri) {
    uri.require_known_keys({"rate",
                            "batch_ms",
                            "seed",
                            "profile",
                            "bias",
                            "bias_tc",
                            "bias_instability",
                            "bias_tau",
                            "gyro_noise",
                            "accel_noise",
                            "mag",
                            "mag_rate",
                            "mag_noise",
                            "disturbance",
                            "field",
                            "dip",
                            "temp",
                            "temp_rise",
                            "temp_slope",
                            "accel_bias",
                            "accel_scale",
                            "mag_hard",
                            "mag_scale",
                            "face_time",
                            "accel_cross"});
    if (!uri.path.empty())
        throw uri.error("path '" + uri.path +
                        "': sim takes no path (options go after '?', e.g. sim:?rate=1000)");
    SimConfig c;
    c.rate_hz = uri.get_double("rate", c.rate_hz, 1, 8000);
    c.batch_ms = uri.get_double("batch_ms", c.batch_ms, 1, 1000);
    c.seed = static_cast<std::uint64_t>(
        uri.get_int("seed", 1, 0, std::numeric_limits<long long>::max()));
    c.profile = uri.get("profile", c.profile);
    if (c.profile != "still" && c.profile != "turns" && c.profile != "mixed" &&
        c.profile != "motion" && c.profile != "faces" && c.profile != "poses" &&
        c.profile != "tumble")
        throw uri.error(
            "profile: expected still, turns, mixed, motion, faces, poses or tumble, "
            "got '" +
            c.profile + "'");
    c.face_time_s = uri.get_double("face_time", c.face_time_s, 0.5, 3600);
    c.accel_bias_m_s2 = get_vec3(uri, "accel_bias", c.accel_bias_m_s2, 1);
    c.accel_scale = get_vec3(uri, "accel_scale", c.accel_scale, 1);
    c.accel_cross = get_vec3(uri, "accel_cross", c.accel_cross, 1);
    c.mag_hard_iron_ut = get_vec3(uri, "mag_hard", c.mag_hard_iron_ut, 1);
    c.mag_scale = get_vec3(uri, "mag_scale", c.mag_scale, 1);
    c.bias_rad_s = get_vec3(uri, "bias", c.bias_rad_s, kDegToRad);
    c.bias_temp_coeff_rad_s_per_c =
        get_vec3(uri, "bias_tc", c.bias_temp_coeff_rad_s_per_c, kDegToRad);
    c.bias_instability =
        uri.get_double("bias_instability", c.bias_instability / kDegToRad, 0, 10) * kDegToRad;
    c.bias_corr_time_s = uri.get_double("bias_tau", c.bias_corr_time_s, 0.01, 1e6);
    c.gyro_noise_density =
        uri.get_double("gyro_noise", c.gyro_noise_density / kDegToRad, 0, 10) * kDegToRad;
    c.accel_noise_density =
        uri.get_double("accel_noise", c.accel_noise_density / kStandardGravity * 1e6, 0, 1e5) *
        1e-6 * kStandardGravity;
    c.has_mag = uri.get_bool("mag", c.has_mag);
    c.mag_rate_hz = uri.get_double("mag_rate", c.mag_rate_hz, 0.1, 8000);
    c.mag_noise_ut = uri.get_double("mag_noise", c.mag_noise_ut, 0, 100);
    c.mag_disturbance = uri.get_bool("disturbance", c.mag_disturbance);
    c.mag_field_ut = uri.get_double("field", c.mag_field_ut, 0, 1000);
    c.mag_dip_deg = uri.get_double("dip", c.mag_dip_deg, -90, 90);
    c.temp_start_c = uri.get_double("temp", c.temp_start_c, -60, 150);
    c.temp_rise_c = uri.get_double("temp_rise", c.temp_rise_c, -100, 100);
    c.temp_slope_c_per_s = uri.get_double("temp_slope", c.temp_slope_c_per_s, -10, 10);
    try {
        c.validate();
    } catch (const std::invalid_argument& e) {
        throw uri.error(e.what());
    }
    return c;
}

}  // namespace imud
