// What a device's heading is referenced to (ATT `heading_ref`), from when its magnetometer last
// corrected it: "true" (referenced, declination known), "magnetic" (referenced), "gyro" (dead
// reckoning: no magnetometer, or its readings stale or rejected as disturbed) or "none" (never
// referenced: no heading is sent). One per device; the estimator thread owns it.
#pragma once

#include <cstdint>

#include "ipc/messages.hpp"

namespace imud {

/// A heading stays referenced this long after the last magnetometer reading the estimator used:
/// the slowest magnetometers imud reads run at 10 Hz, so 2 s is many missed readings, not jitter.
inline constexpr std::int64_t kHeadingFreshNs = 2'000'000'000;

class HeadingReference {
public:
    explicit HeadingReference(bool device_has_mag) : has_mag_(device_has_mag) {}

    /// After each estimator step: `mag_used` is a magnetometer reading the estimator trusted
    /// (not rejected, the field not judged disturbed).
    void observe(std::int64_t t_ns, bool mag_used);

    /// Labels a report whose heading is the estimator's magnetic one: sets heading_ref,
    /// heading_age_s, mag_heading and declination; with a known declination (NaN = unknown)
    /// turns heading and quat to true north. A never-referenced heading is not turned.
    void label(ipc::SampleReport& r, double declination_rad) const;

private:
    bool has_mag_;
    bool referenced_once_ = false;
    std::int64_t last_ns_ = 0;
};

/// `q` (w, x, y, z; sensor→ENU) with its ENU frame turned so that headings grow by `d_rad`
/// (clockwise from north): magnetic → true north for d = the declination.
std::array<double, 4> turn_heading(const std::array<double, 4>& q, double d_rad);

}  // namespace imud
