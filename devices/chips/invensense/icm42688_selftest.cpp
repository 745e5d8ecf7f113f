// ICM-426xx self-test verdict; see icm42688_selftest.hpp.
#include "devices/chips/invensense/icm42688_selftest.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "devices/chips/invensense/icm42688_regs.hpp"

namespace imud::chips::icm426xx {

namespace {

constexpr double kStGyroLsbPerDps = 131.0;   // ±250 dps
constexpr double kStAccelLsbPerMg = 16.384;  // ±2 g
constexpr double kStGyroMinDps = 60;         // absolute limits with an ST code of 0
constexpr double kStAccelMinMg = 50, kStAccelMaxMg = 1200;
constexpr double kStGyroMaxOffsetDps = 20;

std::string st_axis_check(const char* sensor, char axis, double response, unsigned code,
                          double min_abs, double max_abs) {
    const double r = std::abs(response);
    char buf[96];
    if (code == 0) {  // no factory value: the absolute limits
        if (r >= min_abs && r <= max_abs) return "";
        std::snprintf(buf, sizeof buf, " %s %c response %.0f LSB outside the limits;", sensor, axis,
                      r);
        return buf;
    }
    const double ratio = r / self_test_otp_lsb(3, code);
    if (ratio > 0.5 && ratio < 1.5) return "";
    std::snprintf(buf, sizeof buf, " %s %c response %.2f of the factory one (0.5..1.5);", sensor,
                  axis, ratio);
    return buf;
}

}  // namespace

std::string self_test_verdict(const StMeans& off, const StMeans& on,
                              const std::array<std::uint8_t, 3>& accel_codes,
                              const std::array<std::uint8_t, 3>& gyro_codes) {
    std::string why;
    const char* axis = "xyz";
    for (std::size_t i = 0; i < 3; ++i) {
        why += st_axis_check("accel", axis[i], on[i] - off[i], accel_codes[i],
                             kStAccelMinMg * kStAccelLsbPerMg, kStAccelMaxMg * kStAccelLsbPerMg);
        why += st_axis_check("gyro", axis[i], on[3 + i] - off[3 + i], gyro_codes[i],
                             kStGyroMinDps * kStGyroLsbPerDps, 1e12);
        if (std::abs(off[3 + i]) > kStGyroMaxOffsetDps * kStGyroLsbPerDps)
            why += std::string(" gyro ") + axis[i] + " offset over 20 dps;";
    }
    return why;
}

SelfTestResult self_test_result(const std::string& chip, const StMeans& off, const StMeans& on,
                                const std::array<std::uint8_t, 3>& accel_codes,
                                const std::array<std::uint8_t, 3>& gyro_codes) {
    SelfTestResult r;
    r.chip = chip;
    r.method =
        "TDK's ICM-426xx self-test: response (self-test on - off, 200 samples each at ±250 dps / "
        "±2 g) over the factory response of the bank-1/2 ST codes";
    const double inf = std::numeric_limits<double>::infinity();  // open: not encoded
    const char* axis[3] = {"x", "y", "z"};
    for (std::size_t i = 0; i < 3; ++i) {
        const double g = std::abs(on[3 + i] - off[3 + i]);
        const std::string name = std::string("gyro_") + axis[i];
        if (gyro_codes[i] == 0)
            r.checks.push_back(
                self_test_check(name, g / kStGyroLsbPerDps, kStGyroMinDps, inf, "dps"));
        else
            r.checks.push_back(
                self_test_check(name, g / self_test_otp_lsb(3, gyro_codes[i]), 0.5, inf, "ratio"));
    }
    for (std::size_t i = 0; i < 3; ++i)
        r.checks.push_back(self_test_check(std::string("gyro_") + axis[i] + "_offset",
                                           std::abs(off[3 + i]) / kStGyroLsbPerDps, 0,
                                           kStGyroMaxOffsetDps, "dps"));
    for (std::size_t i = 0; i < 3; ++i) {
        const double a = std::abs(on[i] - off[i]);
        const std::string name = std::string("accel_") + axis[i];
        if (accel_codes[i] == 0)
            r.checks.push_back(
                self_test_check(name, a / kStAccelLsbPerMg, kStAccelMinMg, kStAccelMaxMg, "mg"));
        else
            r.checks.push_back(
                self_test_check(name, a / self_test_otp_lsb(3, accel_codes[i]), 0.5, 1.5, "ratio"));
    }
    return r;
}

}  // namespace imud::chips::icm426xx
