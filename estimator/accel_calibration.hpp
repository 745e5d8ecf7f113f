// Six-position (or more) accelerometer calibration: offset and per-axis scale, and cross-axis
// terms when the poses pin them down, fitted to the means of still poses. Pure function;
// `imuctl calibrate accel` calls it and the daemon stores the result per device.
//
// Model, in the sensor frame: raw = K · true + offset, with K the sensitivity matrix (its
// diagonal the per-axis scale, its off-diagonal the cross-axis terms). The correction applied
// to a sample is true = K⁻¹ (raw − offset).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace imud::est {

struct AccelCalibration {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();           ///< [m/s²]
    Eigen::Matrix3d sensitivity = Eigen::Matrix3d::Identity();  ///< K [1]
    Eigen::Matrix3d correction = Eigen::Matrix3d::Identity();   ///< K⁻¹ [1]
    bool cross_axis = false;  ///< off-diagonal terms were fitted (else K is diagonal)
    double residual = 0;      ///< RMS of |corrected pose| − g [m/s²]
    double error_before = 0;  ///< RMS of |raw pose| − g [m/s²]
    double condition = 0;     ///< condition number of the fit's Jacobian [1]
};

inline constexpr std::size_t kMinAccelPoses = 6;

/// Fits to `poses` (the mean raw accelerometer reading of each still pose [m/s²]) against the
/// gravity magnitude `g` [m/s²]. With `try_cross`, cross-axis terms are fitted too when there
/// are enough poses and they are well conditioned; otherwise the diagonal model is used.
/// Returns nullopt, with the reason in *why, when the poses do not determine even the
/// diagonal model (too few, not spread over the axes, not finite) or the fit is implausible.
std::optional<AccelCalibration> fit_accel_calibration(const std::vector<Eigen::Vector3d>& poses,
                                                      double g, bool try_cross, std::string* why);

/// K⁻¹ (raw − offset).
Eigen::Vector3d apply_accel_calibration(const AccelCalibration& c, const Eigen::Vector3d& raw);

}  // namespace imud::est
