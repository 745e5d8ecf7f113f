// The LSM6DSO / LSM6DSOX / ISM330DHCX self-test (CTRL5_C ST_XL / ST_G), the procedure of ST's
// LSM6DSO / LSM6DSOX self-test examples: the accelerometer at 52 Hz ±4 g, then the gyroscope
// at 208 Hz ±2000 dps; after 100 ms one sample discarded and five averaged, with and without
// the positive self-test force; |on − off| per axis within 50..1700 mg and 150..700 dps (the
// limits in ST's LSM6DSO / LSM6DSOX self-test examples). Leaves both sensors off and CTRL5_C 0.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <string>

#include "devices/regbus/register_bus.hpp"
#include "devices/self_test.hpp"

namespace imud::chips::lsm6dsx {

/// Means [LSB] of accel x y z (at ±4 g) then gyro x y z (at ±2000 dps).
using StMeans = std::array<double, 6>;

/// "" when every axis passes, else one " sensor axis response ...;" phrase per failure. Pure.
std::string self_test_verdict(const StMeans& off, const StMeans& on);

/// One check per axis, |on − off| in mg and dps against the same limits. Pure.
SelfTestResult self_test_result(const std::string& chip, const StMeans& off, const StMeans& on);

/// The procedure's means with the force `on` and `off` (what run_self_test judges).
void measure_self_test(bus::RegisterBus& bus,
                       const std::function<void(std::chrono::microseconds)>& sleep, StMeans& off,
                       StMeans& on);

/// Runs the procedure on `bus` (user page, BDU and IF_INC already set); `sleep` does the waits.
/// Returns self_test_verdict(); throws DeviceError when data-ready never comes.
std::string run_self_test(bus::RegisterBus& bus,
                          const std::function<void(std::chrono::microseconds)>& sleep);

}  // namespace imud::chips::lsm6dsx
