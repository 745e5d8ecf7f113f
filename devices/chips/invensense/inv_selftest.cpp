#include "devices/chips/invensense/inv_selftest.hpp"

#include <cmath>
#include <limits>

#include "devices/device.hpp"

namespace imud::chips::inv {

namespace {

constexpr double kInvStGyroLsbPerDps = 131.0;   // ±250 dps
constexpr double kInvStAccelLsbPerMg = 16.384;  // ±2 g
constexpr double kInvStGyroMinRatio = 0.5;
constexpr double kInvStAccelMinRatio = 0.5, kInvStAccelMaxRatio = 1.5;
constexpr double kInvStGyroMinDps = 60;                           // code 0
constexpr double kInvStAccelMinMg = 225, kInvStAccelMaxMg = 675;  // code 0
constexpr double kInvStGyroMaxOffsetDps = 20;
constexpr const char* kInvAxes[] = {"x", "y", "z"};

}  // namespace

double inv_st_otp(std::uint8_t code) {
    if (code == 0) return 0;
    return 2620.0 * std::pow(1.01, static_cast<double>(code) - 1.0);
}

SelfTestResult inv_self_test_result(const std::string& chip, const InvStMeans& off,
                                    const InvStMeans& on,
                                    const std::array<std::uint8_t, 3>& accel_codes,
                                    const std::array<std::uint8_t, 3>& gyro_codes) {
    SelfTestResult r;
    r.chip = chip;
    r.method =
        "InvenSense AN-MPU-6500A-02: response (self-test on - off, 200 samples each at ±250 dps "
        "/ ±2 g) over the factory response 2620·1.01^(code-1) LSB";
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string axis = kInvAxes[i];
        const double str = on[3 + i] - off[3 + i];
        const double otp = inv_st_otp(gyro_codes[i]);
        if (otp > 0)
            r.checks.push_back(
                self_test_check("gyro_" + axis, str / otp, kInvStGyroMinRatio, inf, "ratio"));
        else
            r.checks.push_back(self_test_check("gyro_" + axis, std::abs(str) / kInvStGyroLsbPerDps,
                                               kInvStGyroMinDps, inf, "dps"));
    }
    for (std::size_t i = 0; i < 3; ++i)
        r.checks.push_back(self_test_check("gyro_" + std::string(kInvAxes[i]) + "_offset",
                                           std::abs(off[3 + i]) / kInvStGyroLsbPerDps, 0,
                                           kInvStGyroMaxOffsetDps, "dps"));
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string axis = kInvAxes[i];
        const double str = on[i] - off[i];
        const double otp = inv_st_otp(accel_codes[i]);
        if (otp > 0)
            r.checks.push_back(self_test_check("accel_" + axis, str / otp, kInvStAccelMinRatio,
                                               kInvStAccelMaxRatio, "ratio"));
        else
            r.checks.push_back(self_test_check("accel_" + axis, std::abs(str) / kInvStAccelLsbPerMg,
                                               kInvStAccelMinMg, kInvStAccelMaxMg, "mg"));
    }
    return r;
}

InvStMeans inv_st_average(const InvStRead& read,
                          const std::function<void(std::chrono::microseconds)>& sleep, int n,
                          const std::string& who) {
    InvStMeans sum{};
    int got = 0;
    std::array<std::int16_t, 6> v{};
    for (int polls = 0; got < n && polls < 3 * n; ++polls) {
        if (read(v)) {
            for (std::size_t i = 0; i < 6; ++i) sum[i] += v[i];
            ++got;
        }
        sleep(std::chrono::milliseconds(1));
    }
    if (got == 0) throw DeviceError(who + ": self-test: no data from the chip");
    for (auto& x : sum) x /= got;
    return sum;
}

}  // namespace imud::chips::inv
