// What each report's heading is referenced to (ATT heading_ref), and the turn to true north.
#include "daemon/heading_reference.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace {

using imud::HeadingReference;
using imud::ipc::HeadingRef;
using imud::ipc::SampleReport;

constexpr double kPi = std::numbers::pi;
constexpr std::int64_t kSecond = 1'000'000'000;

SampleReport report_at(std::int64_t t_ns, double heading_rad) {
    SampleReport r;
    r.t_ns = t_ns;
    r.heading = heading_rad;
    // The estimator's quaternion for that heading, level: a turn about up by -heading.
    r.quat = {std::cos(-heading_rad / 2), 0, 0, std::sin(-heading_rad / 2)};
    return r;
}

// The heading a quaternion gives: where the sensor's +y points, clockwise from north.
double heading_of(const std::array<double, 4>& q) {
    const auto [w, x, y, z] = q;
    const double east = 2 * (x * y - w * z), north = 1 - 2 * (x * x + z * z);
    return std::atan2(east, north);
}

TEST(HeadingReference, WithAMagnetometerItIsNoneUntilTheFirstTrustedReading) {
    HeadingReference h(true);
    SampleReport r = report_at(0, 1.0);
    h.observe(0, false);
    h.label(r, NAN);
    EXPECT_EQ(r.heading_ref, HeadingRef::none);
    EXPECT_TRUE(std::isnan(r.mag_heading));
    h.observe(kSecond, true);
    r = report_at(kSecond, 1.0);
    h.label(r, NAN);
    EXPECT_EQ(r.heading_ref, HeadingRef::magnetic);
    EXPECT_DOUBLE_EQ(r.mag_heading, 1.0);
    EXPECT_DOUBLE_EQ(r.heading, 1.0);
    EXPECT_TRUE(std::isnan(r.heading_age_s));
}

TEST(HeadingReference, WithoutAMagnetometerItIsGyroFromTheStartAndNeverTurned) {
    HeadingReference h(false);
    SampleReport r = report_at(5 * kSecond, 0.5);
    h.label(r, 0.1);
    EXPECT_EQ(r.heading_ref, HeadingRef::gyro);
    EXPECT_TRUE(std::isnan(r.heading_age_s));  // never referenced: no age
    EXPECT_DOUBLE_EQ(r.heading, 0.5);          // an arbitrary origin plus a declination is
    EXPECT_DOUBLE_EQ(r.declination, 0.1);      // not a true heading
    EXPECT_TRUE(std::isnan(r.mag_heading));
}

TEST(HeadingReference, StaleOrDisturbedReadingsMakeItGyroWithTheAge) {
    HeadingReference h(true);
    h.observe(10 * kSecond, true);
    for (std::int64_t t = 10 * kSecond; t < 13 * kSecond; t += kSecond / 10)
        h.observe(t + 1, false);  // readings the estimator did not trust (disturbed)
    SampleReport fresh = report_at(12 * kSecond, 2.0);
    h.label(fresh, NAN);
    EXPECT_EQ(fresh.heading_ref, HeadingRef::magnetic);  // 2 s is still fresh
    SampleReport r = report_at(13 * kSecond + kSecond / 2, 2.0);
    h.label(r, NAN);
    EXPECT_EQ(r.heading_ref, HeadingRef::gyro);
    EXPECT_NEAR(r.heading_age_s, 3.5, 1e-9);
    EXPECT_DOUBLE_EQ(r.mag_heading, 2.0);
    h.observe(14 * kSecond, true);
    r = report_at(14 * kSecond, 2.0);
    h.label(r, NAN);
    EXPECT_EQ(r.heading_ref, HeadingRef::magnetic);
}

TEST(HeadingReference, ADeclinationMakesItTrueAndTurnsHeadingAndQuaternion) {
    HeadingReference h(true);
    h.observe(0, true);
    const double decl = 5.2 * kPi / 180;
    SampleReport r = report_at(0, 358.0 * kPi / 180);
    h.label(r, decl);
    EXPECT_EQ(r.heading_ref, HeadingRef::true_north);
    EXPECT_NEAR(r.heading, 3.2 * kPi / 180, 1e-12);  // wrapped into [0, 2π)
    EXPECT_NEAR(r.mag_heading, 358.0 * kPi / 180, 1e-12);
    EXPECT_NEAR(std::remainder(heading_of(r.quat) - r.heading, 2 * kPi), 0, 1e-12);
    EXPECT_NEAR(std::hypot(std::hypot(r.quat[0], r.quat[1]), std::hypot(r.quat[2], r.quat[3])), 1,
                1e-12);
}

TEST(HeadingReference, TurningATiltedQuaternionKeepsItsTilt) {
    // A tilt of 30° about x, then heading 40°: turning by 20° gives heading 60°, same tilt.
    const double a = 30 * kPi / 180;
    const std::array<double, 4> tilt{std::cos(a / 2), std::sin(a / 2), 0, 0};
    const std::array<double, 4> head{std::cos(-40 * kPi / 360), 0, 0, std::sin(-40 * kPi / 360)};
    // head ⊗ tilt
    const std::array<double, 4> q{head[0] * tilt[0], head[0] * tilt[1], head[3] * tilt[1],
                                  head[3] * tilt[0]};
    const auto t = imud::turn_heading(q, 20 * kPi / 180);
    EXPECT_NEAR(heading_of(t) * 180 / kPi, 60, 1e-9);
    // The up component of the sensor's z axis (cos of the tilt) is unchanged.
    auto up_z = [](const std::array<double, 4>& v) { return 1 - 2 * (v[1] * v[1] + v[2] * v[2]); };
    EXPECT_NEAR(up_z(t), up_z(q), 1e-12);
    EXPECT_NEAR(up_z(t), std::cos(a), 1e-12);
}

}  // namespace
