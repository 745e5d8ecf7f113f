// A device's stored calibration: gyro bias, accelerometer offset/scale, magnetometer hard and
// soft iron, each in the sensor frame (before the mount), with when it was measured. Kept in
// the device's state file (daemon/state_store) as a versioned "calibration" object, and
// applied by the device manager: the accelerometer correction to every sample before the
// mount, the mag calibration as the estimator's mag_* parameters (unless imud.conf sets them),
// the gyro bias as the estimator's bias prior.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "devices/mount.hpp"
#include "devices/sample.hpp"
#include "estimator/accel_calibration.hpp"
#include "estimator/estimator.hpp"
#include "estimator/mag_calibration.hpp"

namespace imud {

class CalibrationCollector;

struct GyroCalibration {
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();   ///< [rad/s]
    Eigen::Vector3d sigma = Eigen::Vector3d::Zero();  ///< 1-σ of each axis' bias [rad/s]
    double seconds = 0;                               ///< length of the rest measured [s]
    std::string time;                                 ///< when, ISO 8601 UTC
};

struct AccelCalibrationRecord {
    est::AccelCalibration fit;
    std::string time;  ///< when, ISO 8601 UTC
};

struct MagCalibrationRecord {
    est::MagCalibration fit{Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), 0, 0};
    std::string time;  ///< when, ISO 8601 UTC
};

struct DeviceCalibration {
    std::optional<GyroCalibration> gyro;
    std::optional<AccelCalibrationRecord> accel;
    std::optional<MagCalibrationRecord> mag;
    bool empty() const { return !gyro && !accel && !mag; }
};

inline constexpr int kCalibrationVersion = 1;

/// {"version":1,"gyro":{...},"accel":{...},"mag":{...}} (SI units; imud-protocol(7)).
nlohmann::json calibration_to_json(const DeviceCalibration& c);
/// Throws std::invalid_argument naming the bad field (a foreign version, a wrong type).
DeviceCalibration calibration_from_json(const nlohmann::json& j);
/// One sensor's object as it is sent to a client ("accel" of ?CALIBRATION set requests uses it
/// too); throws std::invalid_argument.
AccelCalibrationRecord accel_record_from_json(const nlohmann::json& j);
MagCalibrationRecord mag_record_from_json(const nlohmann::json& j);

/// What a device slot keeps: the stored calibration, whether imud.conf's mag_* keys win over
/// it, and the collections (?CALIBRATE) that watch its raw samples.
struct SlotCalibration {
    DeviceCalibration stored;
    bool mag_from_conf = false;
    std::vector<std::shared_ptr<CalibrationCollector>> collectors;

    /// The accelerometer correction, in the sensor frame (before the mount).
    Sample apply(const Sample& raw) const;
    /// Feeds the raw sample to every collection; forgets the finished ones.
    void observe(const Sample& raw);
    /// The device is going away: its collections end now.
    void cancel_collections();
};

/// True when these estimator settings (imud.conf's [estimator] or the device's own) set any
/// mag_hard_* or mag_soft_* key.
bool conf_sets_mag(const std::vector<const std::map<std::string, std::string>*>& settings);

/// The stored mag calibration turned into the body frame as the estimator's mag parameters
/// (identity when there is none); nothing when imud.conf sets them.
void apply_mag_params(const SlotCalibration& c, const Mount& m, est::Params& p);
/// The stored gyro bias, in the body frame, as the hybrid method's bias estimate and variance.
void apply_gyro_prior(const SlotCalibration& c, const Mount& m, est::Estimator& e);

class StateStore;
/// At open: reads the stored calibration into `c` and applies it (mag parameters; the gyro
/// prior only when `gyro_prior`, i.e. no estimator state was restored). A bad calibration
/// object is reported in `warning` and ignored.
void restore_calibration(StateStore& store, const std::string& stable_id, const Mount& m,
                         bool gyro_prior, SlotCalibration& c, est::Params& p, est::Estimator& e,
                         std::string& warning);

}  // namespace imud
