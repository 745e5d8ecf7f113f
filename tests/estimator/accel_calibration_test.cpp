// The six-position accelerometer fit: synthetic poses from a known offset, scale and
// cross-axis sensitivity, with and without noise; ill-conditioned pose sets are refused.
#include "estimator/accel_calibration.hpp"

#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace imud::est {
namespace {

constexpr double kG = 9.80665;

// raw = K·(gravity direction·g) + offset for each "up" direction, plus white noise.
std::vector<Eigen::Vector3d> poses_of(const std::vector<Eigen::Vector3d>& ups,
                                      const Eigen::Matrix3d& k, const Eigen::Vector3d& offset,
                                      double noise, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0, noise);
    std::vector<Eigen::Vector3d> out;
    for (const auto& u : ups) {
        Eigen::Vector3d raw = k * (u.normalized() * kG) + offset;
        if (noise > 0) raw += Eigen::Vector3d(n(rng), n(rng), n(rng));
        out.push_back(raw);
    }
    return out;
}

std::vector<Eigen::Vector3d> six_faces() {
    return {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
}

// Faces tilted by a few degrees (a hand-held pose is never exact).
std::vector<Eigen::Vector3d> tilted_faces() {
    auto faces = six_faces();
    const std::vector<Eigen::Vector3d> tilt{{0.03, 0, 0.04},  {0, -0.02, 0},   {0.04, 0.03, 0},
                                            {0, 0.02, -0.03}, {0.01, 0, 0.05}, {-0.04, 0, 0.02}};
    for (std::size_t i = 0; i < faces.size(); ++i) faces[i] += tilt[i];
    return faces;
}

std::vector<Eigen::Vector3d> many_directions(int n) {
    std::mt19937 rng(3);
    std::normal_distribution<double> d(0, 1);
    std::vector<Eigen::Vector3d> out = six_faces();
    while (static_cast<int>(out.size()) < n) out.emplace_back(d(rng), d(rng), d(rng));
    return out;
}

TEST(AccelCalibration, SixFacesRecoverOffsetAndScale) {
    const Eigen::Vector3d offset(0.12, -0.25, 0.3);
    const Eigen::Matrix3d k = Eigen::Vector3d(1.02, 0.97, 1.01).asDiagonal();
    std::string why;
    auto c = fit_accel_calibration(poses_of(tilted_faces(), k, offset, 0), kG, true, &why);
    ASSERT_TRUE(c) << why;
    EXPECT_FALSE(c->cross_axis);  // six poses cannot pin nine unknowns
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(c->offset(i), offset(i), 1e-6);
        EXPECT_NEAR(c->sensitivity(i, i), k(i, i), 1e-6);
    }
    EXPECT_LT(c->residual, 1e-6);
    EXPECT_GT(c->error_before, 0.1);
}

TEST(AccelCalibration, NoisyFacesWithinNoise) {
    const Eigen::Vector3d offset(-0.05, 0.08, 0.2);
    const Eigen::Matrix3d k = Eigen::Vector3d(0.99, 1.03, 0.98).asDiagonal();
    // 0.003 m/s² is a 3 s average of a 300 µg/√Hz sensor at 1 kHz, rounded up.
    auto c = fit_accel_calibration(poses_of(six_faces(), k, offset, 0.003), kG, false, nullptr);
    ASSERT_TRUE(c);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(c->offset(i), offset(i), 0.01);
        EXPECT_NEAR(c->sensitivity(i, i), k(i, i), 0.002);
    }
    // The corrected poses are closer to g than the raw ones.
    EXPECT_LT(c->residual, c->error_before / 5);
}

TEST(AccelCalibration, CrossAxisWithManyPoses) {
    const Eigen::Vector3d offset(0.1, 0.2, -0.15);
    Eigen::Matrix3d k;
    k << 1.02, 0.01, -0.02, 0, 0.98, 0.015, 0, 0, 1.01;  // upper triangular: the fitted form
    std::string why;
    auto c = fit_accel_calibration(poses_of(many_directions(24), k, offset, 0), kG, true, &why);
    ASSERT_TRUE(c) << why;
    EXPECT_TRUE(c->cross_axis);
    EXPECT_NEAR((c->sensitivity - k).cwiseAbs().maxCoeff(), 0, 1e-6);
    EXPECT_NEAR((c->offset - offset).norm(), 0, 1e-6);
    // The same poses without try_cross: diagonal only, a worse but finite fit.
    auto d = fit_accel_calibration(poses_of(many_directions(24), k, offset, 0), kG, false, &why);
    ASSERT_TRUE(d) << why;
    EXPECT_FALSE(d->cross_axis);
    EXPECT_GT(d->residual, c->residual);
}

TEST(AccelCalibration, RefusesIllConditionedPoses) {
    std::string why;
    // Gravity only ever along ±x: y and z scales and offsets are unobservable.
    std::vector<Eigen::Vector3d> ups{{1, 0, 0},     {-1, 0, 0},    {1, 0.01, 0},
                                     {-1, 0, 0.01}, {1, 0, -0.01}, {-1, -0.01, 0}};
    EXPECT_FALSE(fit_accel_calibration(
        poses_of(ups, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0), kG, true, &why));
    EXPECT_NE(why.find("do not determine"), std::string::npos) << why;
    // Too few poses.
    why.clear();
    EXPECT_FALSE(fit_accel_calibration({{0, 0, kG}, {0, 0, -kG}}, kG, false, &why));
    EXPECT_NE(why.find("at least"), std::string::npos) << why;
    // Not finite.
    auto bad = poses_of(six_faces(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0);
    bad[2].x() = NAN;
    EXPECT_FALSE(fit_accel_calibration(bad, kG, false, &why));
}

TEST(AccelCalibration, ApplyCorrects) {
    AccelCalibration c;
    c.offset = {1, 0, 0};
    c.correction = Eigen::Vector3d(0.5, 1, 1).asDiagonal();
    EXPECT_TRUE(apply_accel_calibration(c, {3, 2, 1}).isApprox(Eigen::Vector3d(1, 2, 1)));
}

}  // namespace
}  // namespace imud::est
