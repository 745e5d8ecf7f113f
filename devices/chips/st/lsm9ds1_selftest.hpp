// The LSM9DS1 accelerometer and gyroscope self-test (CTRL_REG10 ST_XL / ST_G), the procedure of
// ST's LSM9DS1 self-test example: the accelerometer alone at 50 Hz ±2 g, then the gyroscope at
// 238 Hz ±2000 dps; after 200 ms (accel) or 800 ms (gyro) one sample discarded and five
// averaged, with and without the self-test force; |on − off| per axis within 70..1500 mg and
// 200..800 dps (the example's limits). The FIFO is left in bypass and both sensors off; the
// core writes its configuration again afterwards.
#pragma once

#include <array>
#include <chrono>
#include <functional>

#include "devices/regbus/register_bus.hpp"
#include "devices/self_test.hpp"

namespace imud::chips::lsm9ds1 {

/// Means [LSB] of accel x y z (at ±2 g) then gyro x y z (at ±2000 dps).
using St9Means = std::array<double, 6>;

/// One check per axis, |on − off| in mg and dps against the limits. Pure.
SelfTestResult lsm9ds1_self_test_result(const St9Means& off, const St9Means& on);

/// Runs the procedure on the accelerometer/gyroscope bus; `sleep` does the waits. Throws
/// DeviceError when data-ready never comes.
SelfTestResult run_lsm9ds1_self_test(bus::RegisterBus& ag,
                                     const std::function<void(std::chrono::microseconds)>& sleep);

}  // namespace imud::chips::lsm9ds1
