// The unit constants of the edges: devices deliver SI (m/s², rad/s, µT) and convert from what the
// hardware reports (g, deg/s, gauss) with these, so every backend uses the same values.
#pragma once

#include <numbers>

namespace imud {

inline constexpr double kStandardGravity = 9.80665;  ///< m/s² per g (CGPM 1901)
inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kGaussToMicroTesla = 100.0;  ///< µT per gauss

}  // namespace imud
