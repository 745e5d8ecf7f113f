#include "daemon/heading_reference.hpp"

#include <cmath>
#include <numbers>

namespace imud {

void HeadingReference::observe(std::int64_t t_ns, bool mag_used) {
    if (!mag_used) return;
    last_ns_ = t_ns;
    referenced_once_ = true;
}

std::array<double, 4> turn_heading(const std::array<double, 4>& q, double d_rad) {
    // Rz(-d) ⊗ q: the world turned clockwise seen from above, so every heading grows by d.
    const double c = std::cos(-d_rad / 2), s = std::sin(-d_rad / 2);
    const auto [w, x, y, z] = q;
    return {c * w - s * z, c * x - s * y, c * y + s * x, c * z + s * w};
}

namespace {

double wrap_two_pi(double a) {
    constexpr double kTwoPi = 2 * std::numbers::pi;
    a = std::fmod(a, kTwoPi);
    return a < 0 ? a + kTwoPi : a;
}

}  // namespace

void HeadingReference::label(ipc::SampleReport& r, double declination_rad) const {
    using ipc::HeadingRef;
    const bool known = std::isfinite(declination_rad);
    r.declination = declination_rad;
    r.heading_age_s = NAN;
    r.mag_heading = NAN;
    if (!referenced_once_) {
        // Without a magnetometer the heading is dead reckoning from the start, from an
        // arbitrary origin; with one that has not corrected it yet it is no heading at all.
        r.heading_ref = has_mag_ ? HeadingRef::none : HeadingRef::gyro;
        return;
    }
    r.mag_heading = r.heading;
    const std::int64_t age_ns = r.t_ns - last_ns_;
    if (age_ns <= kHeadingFreshNs) {
        r.heading_ref = known ? HeadingRef::true_north : HeadingRef::magnetic;
    } else {
        r.heading_ref = HeadingRef::gyro;
        r.heading_age_s = static_cast<double>(age_ns) * 1e-9;
    }
    if (known) {
        r.heading = wrap_two_pi(r.heading + declination_rad);
        r.quat = turn_heading(r.quat, declination_rad);
    }
}

}  // namespace imud
