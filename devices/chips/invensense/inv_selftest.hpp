// The InvenSense self-test verdict shared by the MPU-6500 / MPU-9250 and the ICM-20948 (TDK's
// "MPU-6500 Accelerometer and Gyroscope Self-Test Implementation" app note, AN-MPU-6500A-02,
// which the ICM-20948 datasheet follows): the mean output with the self-test force on minus
// off (the response, STR) against the factory response of the stored code,
// ST_OTP = 2620 / 2^FS · 1.01^(code − 1) LSB (FS 0: ±250 dps, ±2 g). Pass limits:
//   gyro:  STR / ST_OTP > 0.5 (0.5 itself counts as a pass here, as every limit does); a code of 0:
//   |STR| ≥ 60 dps; and the mean at rest |OS| ≤ 20 dps; accel: 0.5 ≤ STR / ST_OTP ≤ 1.5; a code of
//   0: 225 mg ≤ |STR| ≤ 675 mg.
// Pure, plus the averaging loop the cores share (polling through their own read function).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include "devices/self_test.hpp"

namespace imud::chips::inv {

/// Means [LSB] of accel x y z then gyro x y z, taken at ±2 g and ±250 dps.
using InvStMeans = std::array<double, 6>;

/// The factory response [LSB] of a stored self-test code at full-scale code 0; 0 for code 0.
double inv_st_otp(std::uint8_t code);

/// One check per axis (gyro ratio or absolute response, gyro offset, accel ratio or absolute
/// response), from the means with the force `on` and `off` and the factory codes.
SelfTestResult inv_self_test_result(const std::string& chip, const InvStMeans& off,
                                    const InvStMeans& on,
                                    const std::array<std::uint8_t, 3>& accel_codes,
                                    const std::array<std::uint8_t, 3>& gyro_codes);

/// Reads one accel+gyro set [LSB] if the chip has a new one (false: not ready yet).
using InvStRead = std::function<bool(std::array<std::int16_t, 6>&)>;

/// Mean of `n` sets, polling `read` every millisecond (`sleep`) for at most 3·n polls; throws
/// DeviceError naming `who` when no set came.
InvStMeans inv_st_average(const InvStRead& read,
                          const std::function<void(std::chrono::microseconds)>& sleep, int n,
                          const std::string& who);

}  // namespace imud::chips::inv
