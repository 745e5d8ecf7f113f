// LSM6DSO-family self-test; see lsm6dsx_selftest.hpp.
#include "devices/chips/st/lsm6dsx_selftest.hpp"

#include <cmath>
#include <cstdio>

#include "devices/byte_order.hpp"
#include "devices/chips/st/lsm6dsx_regs.hpp"

namespace imud::chips::lsm6dsx {

namespace {

constexpr double kStMgPerLsb = 0.122;   // ±4 g
constexpr double kStDpsPerLsb = 0.070;  // ±2000 dps
constexpr double kStAccelMinMg = 50, kStAccelMaxMg = 1700;
constexpr double kStGyroMinDps = 150, kStGyroMaxDps = 700;
constexpr std::uint8_t kStCtrl1Xl52Hz4g = 0x38;
constexpr std::uint8_t kStCtrl2G208Hz2000dps = 0x5c;
constexpr std::uint8_t kStXlPositive = 0x01;  // CTRL5_C ST_XL = 01
constexpr std::uint8_t kStGPositive = 0x04;   // CTRL5_C ST_G = 01
constexpr int kStDrdyPolls = 200;             // × 1 ms: ≥ 10 periods at 52 Hz
constexpr int kStSamples = 5;

void st_wait_ready(bus::RegisterBus& bus, std::uint8_t bit,
                   const std::function<void(std::chrono::microseconds)>& sleep) {
    for (int i = 0; !(bus.read_u8(kStatusReg) & bit); ++i) {
        if (i == kStDrdyPolls)
            throw DeviceError(bus.name() + ": self-test: no data-ready from the " +
                              (bit == kStatusXlda ? "accelerometer" : "gyroscope"));
        sleep(std::chrono::milliseconds(1));
    }
}

/// After the 100 ms settling: one sample discarded, the mean of five [LSB].
std::array<double, 3> st_mean(bus::RegisterBus& bus, std::uint8_t reg, std::uint8_t bit,
                              const std::function<void(std::chrono::microseconds)>& sleep) {
    sleep(std::chrono::milliseconds(100));
    std::array<std::uint8_t, 6> d{};
    st_wait_ready(bus, bit, sleep);
    bus.read(reg, d);
    std::array<double, 3> sum{};
    for (int n = 0; n < kStSamples; ++n) {
        st_wait_ready(bus, bit, sleep);
        bus.read(reg, d);
        for (std::size_t i = 0; i < 3; ++i) sum[i] += le_i16(&d[2 * i]);
    }
    for (auto& v : sum) v /= kStSamples;
    return sum;
}

}  // namespace

std::string self_test_verdict(const StMeans& off, const StMeans& on) {
    static constexpr const char* kAxis[3] = {"x", "y", "z"};
    std::string why;
    char buf[128];
    for (std::size_t i = 0; i < 6; ++i) {
        const bool accel = i < 3;
        const double d = std::fabs(on[i] - off[i]) * (accel ? kStMgPerLsb : kStDpsPerLsb);
        const double lo = accel ? kStAccelMinMg : kStGyroMinDps;
        const double hi = accel ? kStAccelMaxMg : kStGyroMaxDps;
        if (d >= lo && d <= hi) continue;
        std::snprintf(buf, sizeof buf, " %s %s response %.0f %s outside %.0f..%.0f;",
                      accel ? "accel" : "gyro", kAxis[i % 3], d, accel ? "mg" : "dps", lo, hi);
        why += buf;
    }
    return why;
}

SelfTestResult self_test_result(const std::string& chip, const StMeans& off, const StMeans& on) {
    static constexpr const char* kAxis[3] = {"x", "y", "z"};
    SelfTestResult r;
    r.chip = chip;
    r.method =
        "ST's LSM6DSO / LSM6DSOX self-test: |positive self-test on - off| of 5 samples, accel at "
        "52 Hz ±4 g, gyro at 208 Hz ±2000 dps";
    for (std::size_t i = 0; i < 6; ++i) {
        const bool accel = i < 3;
        r.checks.push_back(
            self_test_check(std::string(accel ? "accel_" : "gyro_") + kAxis[i % 3],
                            std::fabs(on[i] - off[i]) * (accel ? kStMgPerLsb : kStDpsPerLsb),
                            accel ? kStAccelMinMg : kStGyroMinDps,
                            accel ? kStAccelMaxMg : kStGyroMaxDps, accel ? "mg" : "dps"));
    }
    return r;
}

std::string run_self_test(bus::RegisterBus& bus,
                          const std::function<void(std::chrono::microseconds)>& sleep) {
    StMeans off{}, on{};
    measure_self_test(bus, sleep, off, on);
    return self_test_verdict(off, on);
}

void measure_self_test(bus::RegisterBus& bus,
                       const std::function<void(std::chrono::microseconds)>& sleep, StMeans& off,
                       StMeans& on) {
    bus.write_u8(kCtrl2G, 0x00);
    bus.write_u8(kCtrl1Xl, kStCtrl1Xl52Hz4g);
    auto a = st_mean(bus, kOutXLA, kStatusXlda, sleep);
    bus.write_u8(kCtrl5C, kStXlPositive);
    auto b = st_mean(bus, kOutXLA, kStatusXlda, sleep);
    bus.write_u8(kCtrl5C, 0x00);
    bus.write_u8(kCtrl1Xl, 0x00);
    for (std::size_t i = 0; i < 3; ++i) {
        off[i] = a[i];
        on[i] = b[i];
    }
    bus.write_u8(kCtrl2G, kStCtrl2G208Hz2000dps);
    a = st_mean(bus, kOutXLG, kStatusGda, sleep);
    bus.write_u8(kCtrl5C, kStGPositive);
    b = st_mean(bus, kOutXLG, kStatusGda, sleep);
    bus.write_u8(kCtrl5C, 0x00);
    bus.write_u8(kCtrl2G, 0x00);
    for (std::size_t i = 0; i < 3; ++i) {
        off[3 + i] = a[i];
        on[3 + i] = b[i];
    }
}

}  // namespace imud::chips::lsm6dsx
