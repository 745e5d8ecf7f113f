// One ?CALIBRATE collection: the raw samples (sensor frame, before any calibration or mount)
// of one device over a span of its own time stamps. The estimator thread feeds it (under the
// device table's lock); the calibration worker waits for it and reads the result.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "devices/sample.hpp"

namespace imud {

struct CollectedSamples {
    std::size_t n = 0;                                   ///< samples with gyro and accel
    Eigen::Vector3d gyr_mean = Eigen::Vector3d::Zero();  ///< [rad/s]
    Eigen::Vector3d gyr_std = Eigen::Vector3d::Zero();   ///< per axis [rad/s]
    Eigen::Vector3d acc_mean = Eigen::Vector3d::Zero();  ///< [m/s²]
    Eigen::Vector3d acc_std = Eigen::Vector3d::Zero();   ///< per axis [m/s²]
    double seconds = 0;                                  ///< first to last sample [s]
    std::vector<Eigen::Vector3d> mag;                    ///< raw readings [µT], in order
};

class CalibrationCollector {
public:
    /// Collects `seconds` of samples from the first one it sees; keeps at most `max_mag`
    /// magnetometer readings (the later ones are dropped).
    CalibrationCollector(double seconds, std::size_t max_mag);

    void observe(const Sample& raw);
    bool finished() const;
    /// Until finished or cancelled, at most `timeout`; true when finished.
    bool wait(std::chrono::milliseconds timeout);
    void cancel();
    bool cancelled() const;
    CollectedSamples result() const;

private:
    const std::int64_t span_ns_;
    const std::size_t max_mag_;
    mutable std::mutex mu_;
    std::condition_variable cv_;
    bool finished_ = false, cancelled_ = false;
    std::int64_t first_ns_ = 0, last_ns_ = 0;
    std::size_t n_ = 0;
    Eigen::Vector3d gyr_mean_ = Eigen::Vector3d::Zero(), gyr_m2_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d acc_mean_ = Eigen::Vector3d::Zero(), acc_m2_ = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> mag_;
};

}  // namespace imud
