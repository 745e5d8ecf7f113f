// The ICM-426xx self-test verdict (TDK's procedure, see icm42688_regs.hpp): pure, from the mean
// outputs with and without the self-test force and the factory ST codes.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "devices/self_test.hpp"

namespace imud::chips::icm426xx {

/// Means [LSB] of accel x y z then gyro x y z, taken at ±2 g and ±250 dps (FS code 3).
using StMeans = std::array<double, 6>;

/// "" when every axis passes; else one " sensor axis ...;" phrase per failure: a response
/// |on − off| outside (0.5, 1.5) of the factory one (code 0: outside gyro ≥ 60 dps, accel
/// 50..1200 mg), or a gyro mean at rest beyond 20 dps.
std::string self_test_verdict(const StMeans& off, const StMeans& on,
                              const std::array<std::uint8_t, 3>& accel_codes,
                              const std::array<std::uint8_t, 3>& gyro_codes);

/// The same judgement as one check per axis (response over the factory one, or the absolute
/// response for a code of 0, and the gyro offset at rest). Pure.
SelfTestResult self_test_result(const std::string& chip, const StMeans& off, const StMeans& on,
                                const std::array<std::uint8_t, 3>& accel_codes,
                                const std::array<std::uint8_t, 3>& gyro_codes);

}  // namespace imud::chips::icm426xx
