// The stored calibration: its JSON round trip and refusals, the state file keeping it across
// estimator saves, and its application to samples and estimator parameters.
#include "daemon/calibration_store.hpp"

#include <stdlib.h>

#include <filesystem>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "daemon/state_store.hpp"

namespace imud {
namespace {

DeviceCalibration sample_calibration() {
    DeviceCalibration c;
    c.gyro = GyroCalibration{{0.01, -0.02, 0.003}, {1e-4, 1e-4, 2e-4}, 5, "2026-01-01T00:00:00Z"};
    AccelCalibrationRecord a;
    a.fit.offset = {0.1, -0.2, 0.3};
    a.fit.sensitivity = Eigen::Vector3d(1.02, 0.97, 1.01).asDiagonal();
    a.fit.correction = a.fit.sensitivity.inverse();
    c.accel = a;
    MagCalibrationRecord m;
    m.fit.offset = {20, -15, 10};
    m.fit.soft_iron = Eigen::Vector3d(0.95, 1, 1.05).asDiagonal();
    m.fit.field_ut = 48;
    c.mag = m;
    return c;
}

TEST(CalibrationStore, JsonRoundTrip) {
    const DeviceCalibration c = sample_calibration();
    const DeviceCalibration back = calibration_from_json(calibration_to_json(c));
    ASSERT_TRUE(back.gyro && back.accel && back.mag);
    EXPECT_TRUE(back.gyro->bias.isApprox(c.gyro->bias));
    EXPECT_TRUE(back.accel->fit.correction.isApprox(c.accel->fit.correction));
    EXPECT_FALSE(back.accel->fit.cross_axis);
    EXPECT_TRUE(back.mag->fit.soft_iron.isApprox(c.mag->fit.soft_iron));
    EXPECT_EQ(back.gyro->time, "2026-01-01T00:00:00Z");
}

TEST(CalibrationStore, RefusesForeignOrBadObjects) {
    nlohmann::json j = calibration_to_json(sample_calibration());
    j["version"] = 2;
    EXPECT_THROW(calibration_from_json(j), std::invalid_argument);
    j = calibration_to_json(sample_calibration());
    j["accel"]["scale"] = {1, 0, 1};
    EXPECT_THROW(calibration_from_json(j), std::invalid_argument);
    j = calibration_to_json(sample_calibration());
    j["mag"]["hard_iron"] = "x";
    EXPECT_THROW(calibration_from_json(j), std::invalid_argument);
}

TEST(CalibrationStore, AccelAppliedInTheSensorFrame) {
    SlotCalibration s;
    s.stored = sample_calibration();
    Sample raw;
    raw.valid = kHasAcc | kHasGyr;
    raw.acc = {0.1, -0.2, 0.3 + 1.01 * 9.8};
    const Sample out = s.apply(raw);
    EXPECT_NEAR(out.acc[0], 0, 1e-12);
    EXPECT_NEAR(out.acc[2], 9.8, 1e-12);
}

TEST(CalibrationStore, MagParamsFollowTheMountUnlessConfSetsThem) {
    SlotCalibration s;
    s.stored = sample_calibration();
    const Mount m = Mount::of(parse_mount("rot-z-90"), std::nullopt);
    est::Params p;
    apply_mag_params(s, m, p);
    // The sensor's x axis points along body y under rot-z-90: the hard iron turns with it.
    const Vec3d h = rotate(m.mag, {20, -15, 10});
    EXPECT_NEAR(p.mag_hard_x, h[0], 1e-9);
    EXPECT_NEAR(p.mag_hard_y, h[1], 1e-9);
    EXPECT_NEAR(p.mag_soft_xx, 1.0, 1e-9);  // sensor y's 1.0 now on body x
    s.mag_from_conf = true;
    est::Params untouched;
    apply_mag_params(s, m, untouched);
    EXPECT_EQ(untouched.mag_hard_x, 0);
    const std::map<std::string, std::string> conf{{"mag_soft_xy", "0.1"}}, other{{"tau_acc", "3"}};
    EXPECT_TRUE(conf_sets_mag({&other, &conf}));
    EXPECT_FALSE(conf_sets_mag({&other}));
}

TEST(CalibrationStore, GyroPriorIsTheBodyFrameBiasAndVariance) {
    SlotCalibration s;
    s.stored = sample_calibration();
    const Mount m = Mount::of(parse_mount("rot-z-90"), std::nullopt);
    est::Estimator e;
    apply_gyro_prior(s, m, e);
    const Vec3d b = rotate(m.imu, {0.01, -0.02, 0.003});
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(e.state().hybrid.bias.b[i], b[i], 1e-12);
    // σ 1e-4 on sensor x and y, 2e-4 on z: the variances swap x and y under a turn about z.
    EXPECT_NEAR(e.state().hybrid.bias.p[0], 1e-8, 1e-20);
    EXPECT_NEAR(e.state().hybrid.bias.p[8], 4e-8, 1e-20);
    // The first estimate reports it.
    est::Input in;
    in.dt = 0.01;
    in.acc = {0, 0, 9.81};
    const est::Output out = e.update(in);
    EXPECT_NEAR(out.bias.x(), b[0], 1e-6);
    EXPECT_LT(out.bias_sigma, 3e-4);
}

TEST(CalibrationStore, StateFileKeepsItAcrossEstimatorSaves) {
    char tmpl[] = "/tmp/imud-calib-XXXXXX";
    const std::string dir = mkdtemp(tmpl);
    {
        StateStore store(dir);
        // Before any estimator state: a file with the calibration alone, no warning on load.
        store.save_calibration("dev-1", calibration_to_json(sample_calibration()));
        std::string problem;
        EXPECT_FALSE(store.load("dev-1", &problem));
        EXPECT_EQ(problem, "");
        est::Estimator e;
        store.save("dev-1", e.state(), "hybrid");
    }
    StateStore fresh(dir);  // nothing cached: read back from the file
    std::string problem;
    EXPECT_TRUE(fresh.load("dev-1", &problem)) << problem;
    const DeviceCalibration back = calibration_from_json(fresh.load_calibration("dev-1"));
    EXPECT_TRUE(back.gyro && back.accel && back.mag);
    fresh.save_calibration("dev-1", nullptr);
    EXPECT_TRUE(fresh.load_calibration("dev-1").is_null());
    EXPECT_TRUE(fresh.load("dev-1", &problem)) << "estimator state kept";
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace imud
