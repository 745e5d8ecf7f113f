#include "devices/chips/st/lsm9ds1_selftest.hpp"

#include <cmath>

#include "devices/byte_order.hpp"
#include "devices/chips/st/lsm9ds1_regs.hpp"
#include "devices/device.hpp"

namespace imud::chips::lsm9ds1 {

namespace {

constexpr double kSt9AccelMgPerLsb = 0.061;  // ±2 g (Table 3)
constexpr double kSt9GyroDpsPerLsb = 0.070;  // ±2000 dps
constexpr double kSt9AccelMinMg = 70, kSt9AccelMaxMg = 1500;
constexpr double kSt9GyroMinDps = 200, kSt9GyroMaxDps = 800;
constexpr std::uint8_t kSt9Xl50Hz2g = 2 << 5;                 // CTRL_REG6_XL: ODR_XL 50 Hz, ±2 g
constexpr std::uint8_t kSt9G238Hz2000 = (4 << 5) | (3 << 3);  // CTRL_REG1_G: 238 Hz, ±2000
constexpr std::chrono::milliseconds kSt9WaitXl{200}, kSt9WaitG{800};
constexpr int kSt9Samples = 5;
constexpr int kSt9MaxPolls = 200;  // × 1 ms for one data-ready at 50 Hz and more
constexpr const char* kSt9Axes[] = {"x", "y", "z"};

using St9Sleep = std::function<void(std::chrono::microseconds)>;

// Waits for `ready` in STATUS_REG, then reads the three axes at `out_reg`.
std::array<double, 3> st9_read(bus::RegisterBus& ag, std::uint8_t ready, std::uint8_t out_reg,
                               const St9Sleep& sleep) {
    for (int i = 0; !(ag.read_u8(kStatusReg) & ready); ++i) {
        if (i >= kSt9MaxPolls) throw DeviceError(ag.name() + ": lsm9ds1: self-test: no data-ready");
        sleep(std::chrono::milliseconds(1));
    }
    std::array<std::uint8_t, 6> d{};
    ag.read(out_reg, d);
    return {double(le_i16(&d[0])), double(le_i16(&d[2])), double(le_i16(&d[4]))};
}

// One sample discarded, then the mean of kSt9Samples.
std::array<double, 3> st9_mean(bus::RegisterBus& ag, std::uint8_t ready, std::uint8_t out_reg,
                               const St9Sleep& sleep) {
    st9_read(ag, ready, out_reg, sleep);
    std::array<double, 3> sum{};
    for (int n = 0; n < kSt9Samples; ++n) {
        const auto v = st9_read(ag, ready, out_reg, sleep);
        for (std::size_t i = 0; i < 3; ++i) sum[i] += v[i] / kSt9Samples;
    }
    return sum;
}

}  // namespace

SelfTestResult lsm9ds1_self_test_result(const St9Means& off, const St9Means& on) {
    SelfTestResult r;
    r.chip = "lsm9ds1";
    r.method =
        "ST's LSM9DS1 self-test: |self-test on - off| of 5 samples, accel at 50 Hz ±2 g, gyro at "
        "238 Hz ±2000 dps";
    for (std::size_t i = 0; i < 3; ++i)
        r.checks.push_back(self_test_check("accel_" + std::string(kSt9Axes[i]),
                                           std::abs(on[i] - off[i]) * kSt9AccelMgPerLsb,
                                           kSt9AccelMinMg, kSt9AccelMaxMg, "mg"));
    for (std::size_t i = 0; i < 3; ++i)
        r.checks.push_back(self_test_check("gyro_" + std::string(kSt9Axes[i]),
                                           std::abs(on[3 + i] - off[3 + i]) * kSt9GyroDpsPerLsb,
                                           kSt9GyroMinDps, kSt9GyroMaxDps, "dps"));
    return r;
}

SelfTestResult run_lsm9ds1_self_test(bus::RegisterBus& ag, const St9Sleep& sleep) {
    St9Means off{}, on{};
    ag.write_u8(kFifoCtrl, kFifoModeBypass);  // the data registers show the newest set
    ag.write_u8(kCtrlReg10, 0);
    // Accelerometer alone.
    ag.write_u8(kCtrlReg1G, 0);
    ag.write_u8(kCtrlReg6Xl, kSt9Xl50Hz2g);
    sleep(kSt9WaitXl);
    auto a = st9_mean(ag, kStatusXlda, kOutXLXl, sleep);
    ag.write_u8(kCtrlReg10, kCtrl10StXl);
    sleep(kSt9WaitXl);
    auto b = st9_mean(ag, kStatusXlda, kOutXLXl, sleep);
    ag.write_u8(kCtrlReg10, 0);
    for (std::size_t i = 0; i < 3; ++i) {
        off[i] = a[i];
        on[i] = b[i];
    }
    // Gyroscope (the accelerometer off).
    ag.write_u8(kCtrlReg6Xl, 0);
    ag.write_u8(kCtrlReg1G, kSt9G238Hz2000);
    sleep(kSt9WaitG);
    a = st9_mean(ag, kStatusGda, kOutXLG, sleep);
    ag.write_u8(kCtrlReg10, kCtrl10StG);
    sleep(kSt9WaitG);
    b = st9_mean(ag, kStatusGda, kOutXLG, sleep);
    ag.write_u8(kCtrlReg10, 0);
    ag.write_u8(kCtrlReg1G, 0);
    for (std::size_t i = 0; i < 3; ++i) {
        off[3 + i] = a[i];
        on[3 + i] = b[i];
    }
    return lsm9ds1_self_test_result(off, on);
}

}  // namespace imud::chips::lsm9ds1
