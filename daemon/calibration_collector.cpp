#include "daemon/calibration_collector.hpp"

#include <cmath>

namespace imud {
namespace {

Eigen::Vector3d vec_of(const Vec3d& v) { return {v[0], v[1], v[2]}; }

// Welford's running mean and sum of squared deviations: no cancellation over long spans.
void welford(Eigen::Vector3d& mean, Eigen::Vector3d& m2, const Eigen::Vector3d& x, std::size_t n) {
    const Eigen::Vector3d d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d.cwiseProduct(x - mean);
}

}  // namespace

CalibrationCollector::CalibrationCollector(double seconds, std::size_t max_mag)
    : span_ns_(static_cast<std::int64_t>(seconds * 1e9)), max_mag_(max_mag) {}

void CalibrationCollector::observe(const Sample& raw) {
    bool now_finished = false;
    {
        std::lock_guard lock(mu_);
        if (finished_ || cancelled_) return;
        if (n_ == 0 && mag_.empty()) first_ns_ = raw.t_ns;
        if (raw.t_ns - first_ns_ > span_ns_) {
            finished_ = now_finished = true;
        } else {
            last_ns_ = raw.t_ns;
            if (raw.has(kHasGyr) && raw.has(kHasAcc)) {
                ++n_;
                welford(gyr_mean_, gyr_m2_, vec_of(raw.gyr), n_);
                welford(acc_mean_, acc_m2_, vec_of(raw.acc), n_);
            }
            if (raw.has(kHasMag) && mag_.size() < max_mag_) mag_.push_back(vec_of(raw.mag));
        }
    }
    if (now_finished) cv_.notify_all();
}

bool CalibrationCollector::finished() const {
    std::lock_guard lock(mu_);
    return finished_ || cancelled_;
}

bool CalibrationCollector::wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mu_);
    cv_.wait_for(lock, timeout, [this] { return finished_ || cancelled_; });
    return finished_;
}

void CalibrationCollector::cancel() {
    {
        std::lock_guard lock(mu_);
        cancelled_ = true;
    }
    cv_.notify_all();
}

bool CalibrationCollector::cancelled() const {
    std::lock_guard lock(mu_);
    return cancelled_;
}

CollectedSamples CalibrationCollector::result() const {
    std::lock_guard lock(mu_);
    CollectedSamples r;
    r.n = n_;
    r.gyr_mean = gyr_mean_;
    r.acc_mean = acc_mean_;
    if (n_ > 1) {
        r.gyr_std = (gyr_m2_ / static_cast<double>(n_ - 1)).cwiseSqrt();
        r.acc_std = (acc_m2_ / static_cast<double>(n_ - 1)).cwiseSqrt();
    }
    r.seconds = static_cast<double>(last_ns_ - first_ns_) * 1e-9;
    r.mag = mag_;
    return r;
}

}  // namespace imud
