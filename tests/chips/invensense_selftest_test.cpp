// The InvenSense self-tests (devices/chips/invensense/inv_selftest.*, the MPU-6500 / MPU-9250
// procedure in inv_mpu_selftest.cpp) against the register model's self-test force and factory
// codes: a healthy chip passes and streams on as configured, a weak or too strong response
// fails the axis it is on, a code of 0 falls back to the absolute limits.
#include <chrono>

#include <gtest/gtest.h>

#include "devices/chips/invensense/icm20948.hpp"
#include "devices/chips/invensense/inv_mpu_core.hpp"
#include "devices/chips/invensense/inv_selftest.hpp"
#include "devices/units.hpp"
#include "tests/chip_models/invensense_icm20948_model.hpp"
#include "tests/chip_models/invensense_mpu_model.hpp"
#include "tests/chips/invensense_test_util.hpp"

namespace imud {
namespace {

using chips::inv::InvMpuCore;
using chips::inv::InvMpuVariant;
using models::InvMpuModel;
using models::InvMpuModelChip;
using models::ModelBus;
using testing_inv::model_args;

const Vec3d kStill{0.01, -0.02, 0.005};  // rad/s: a small bias
const Vec3d kLevel{0, 0, kStandardGravity};

// An MPU whose waits run the model at rest, level.
struct StMpuRig {
    explicit StMpuRig(InvMpuModelChip chip = InvMpuModelChip::mpu9250,
                      InvMpuVariant asked = InvMpuVariant::mpu9250)
        : model(chip) {
        auto a = model_args(model, &bus);
        a.options = {{"mag", "none"}};
        chips::inv::InvTiming t;
        t.sleep = [this](std::chrono::microseconds d) {
            model.advance(std::chrono::duration<double>(d).count(), kStill, kLevel, {}, 30);
        };
        core = std::make_unique<InvMpuCore>(asked, std::move(a), t);
    }
    const SelfTestCheck& check(const SelfTestResult& r, const std::string& name) {
        for (const auto& c : r.checks)
            if (c.name == name) return c;
        throw std::runtime_error("no check " + name);
    }
    InvMpuModel model;
    ModelBus* bus = nullptr;
    std::unique_ptr<InvMpuCore> core;
};

TEST(InvMpuSelfTest, AHealthyChipPassesAndStreamsOnAsConfigured) {
    StMpuRig rig;
    rig.core->probe();
    const auto before = std::vector<std::uint8_t>{rig.model.peek(0x19), rig.model.peek(0x1a),
                                                  rig.model.peek(0x1b), rig.model.peek(0x1c)};
    const SelfTestResult r = rig.core->self_test();
    EXPECT_TRUE(r.error.empty());
    EXPECT_EQ(r.chip, "mpu9250");
    ASSERT_EQ(r.checks.size(), 9u);
    EXPECT_TRUE(r.passed());
    for (const auto& c : r.checks) {
        if (c.unit != "ratio") continue;
        EXPECT_NEAR(c.value, 1.0, 0.01) << c.name;  // the model answers with the factory response
    }
    // 0.01 rad/s = 0.57 dps at rest, well inside 20 dps.
    EXPECT_NEAR(rig.check(r, "gyro_x_offset").value, 0.573, 0.02);
    // The user's configuration is back (100 Hz, ±1000 dps, ±4 g), the force off, FIFO running.
    EXPECT_EQ((std::vector<std::uint8_t>{rig.model.peek(0x19), rig.model.peek(0x1a),
                                         rig.model.peek(0x1b), rig.model.peek(0x1c)}),
              before);
    EXPECT_EQ(rig.model.peek(0x23) & 0x08, 0x08);
    rig.model.advance(0.1, kStill, kLevel, {}, 30);
    std::vector<Sample> out;
    const auto res = rig.core->read(out);
    EXPECT_NEAR(static_cast<double>(res.samples), 10, 1);
    ASSERT_FALSE(out.empty());
    EXPECT_NEAR(out.back().acc[2], kStandardGravity, 0.01);  // no self-test force left
}

TEST(InvMpuSelfTest, AWeakGyroOrStrongAccelFailsItsAxis) {
    StMpuRig rig(InvMpuModelChip::mpu6500, InvMpuVariant::mpu6500);
    rig.model.st_gain[4] = 0.3;  // gyro y: 30 % of the factory response
    rig.model.st_gain[0] = 1.8;  // accel x: 180 %
    rig.core->probe();
    const SelfTestResult r = rig.core->self_test();
    EXPECT_FALSE(r.passed());
    EXPECT_FALSE(rig.check(r, "gyro_y").passed);
    EXPECT_NEAR(rig.check(r, "gyro_y").value, 0.3, 0.01);
    EXPECT_FALSE(rig.check(r, "accel_x").passed);
    EXPECT_NEAR(rig.check(r, "accel_x").value, 1.8, 0.01);
    EXPECT_TRUE(rig.check(r, "gyro_x").passed);
    EXPECT_TRUE(rig.check(r, "accel_y").passed);
    EXPECT_TRUE(rig.check(r, "accel_z").passed);
}

TEST(InvMpuSelfTest, ACodeOfZeroUsesTheAbsoluteLimits) {
    StMpuRig rig;
    rig.model.st_codes[2] = 0;         // accel z
    rig.model.st_codes[5] = 0;         // gyro z
    rig.model.st_zero_accel_mg = 800;  // above 675 mg
    rig.core->probe();
    const SelfTestResult r = rig.core->self_test();
    const auto& gz = rig.check(r, "gyro_z");
    EXPECT_EQ(gz.unit, "dps");
    EXPECT_NEAR(gz.value, 100, 1);
    EXPECT_TRUE(gz.passed);
    const auto& az = rig.check(r, "accel_z");
    EXPECT_EQ(az.unit, "mg");
    EXPECT_NEAR(az.value, 800, 2);
    EXPECT_FALSE(az.passed);
}

TEST(InvMpuSelfTest, TheMpu6050HasNone) {
    StMpuRig rig(InvMpuModelChip::mpu6050, InvMpuVariant::mpu6050);
    rig.core->probe();
    try {
        rig.core->self_test();
        FAIL() << "no error";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("no chip self-test"), std::string::npos) << e.what();
    }
}

struct StIcmRig {
    StIcmRig() {
        auto a = model_args(model, &bus);
        a.options = {{"mag", "none"}};
        chips::inv::InvTiming t;
        t.sleep = [this](std::chrono::microseconds d) {
            model.advance(std::chrono::duration<double>(d).count(), kStill, kLevel, {}, 30);
        };
        core = std::make_unique<chips::inv::Icm20948>(std::move(a), t);
    }
    models::Icm20948Model model;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::inv::Icm20948> core;
};

TEST(Icm20948SelfTest, AHealthyChipPassesAndStreamsOn) {
    StIcmRig rig;
    rig.core->probe();
    const std::uint8_t gyro_cfg = rig.model.peek(2, 0x01), div = rig.model.peek(2, 0x00);
    const SelfTestResult r = rig.core->self_test();
    EXPECT_EQ(r.chip, "icm20948");
    ASSERT_EQ(r.checks.size(), 9u);
    EXPECT_TRUE(r.passed());
    for (const auto& c : r.checks) {
        if (c.unit == "ratio") {
            EXPECT_NEAR(c.value, 1.0, 0.01) << c.name;
        }
    }
    EXPECT_EQ(rig.model.peek(2, 0x01), gyro_cfg);
    EXPECT_EQ(rig.model.peek(2, 0x00), div);
    EXPECT_EQ(rig.model.peek(2, 0x02), 0);  // the force is off again
    EXPECT_EQ(rig.model.peek(2, 0x15), 0);
    rig.model.advance(0.1, kStill, kLevel, {}, 30);
    std::vector<Sample> out;
    rig.core->read(out);
    ASSERT_FALSE(out.empty());
    EXPECT_NEAR(out.back().acc[2], kStandardGravity, 0.01);
}

TEST(Icm20948SelfTest, AWeakAccelFails) {
    StIcmRig rig;
    rig.model.st_gain[1] = 0.4;  // accel y: 40 % of the factory response
    rig.core->probe();
    const SelfTestResult r = rig.core->self_test();
    EXPECT_FALSE(r.passed());
    for (const auto& c : r.checks) EXPECT_EQ(c.passed, c.name != "accel_y") << c.name;
}

TEST(InvSelfTestVerdict, Limits) {
    namespace inv = chips::inv;
    EXPECT_DOUBLE_EQ(inv::inv_st_otp(1), 2620);
    EXPECT_NEAR(inv::inv_st_otp(101), 2620 * 2.7048, 1);
    EXPECT_EQ(inv::inv_st_otp(0), 0);
    const std::array<std::uint8_t, 3> codes{1, 1, 1};
    const inv::InvStMeans off{0, 0, 16384, 100, -100, 0};  // gyro offsets 0.76 dps
    // accel ratios 0.5, 1.5, 1.51; gyro ratios 0.51, 0.5 (not > 0.5), 2.
    const inv::InvStMeans on{1310, 3930, 16384 + 3956, 100 + 1336, -100 + 1310, 5240};
    const SelfTestResult r = inv::inv_self_test_result("mpu6500", off, on, codes, codes);
    std::map<std::string, bool> pass;
    for (const auto& c : r.checks) pass[c.name] = c.passed;
    EXPECT_TRUE(pass["accel_x"]);
    EXPECT_TRUE(pass["accel_y"]);
    EXPECT_FALSE(pass["accel_z"]);
    EXPECT_TRUE(pass["gyro_x"]);
    EXPECT_TRUE(pass["gyro_y"]);  // 0.5 is on the limit: ">" in the app note, kept inclusive here
    EXPECT_TRUE(pass["gyro_z"]);
    // A gyro offset of 21 dps fails.
    inv::InvStMeans off2 = off;
    off2[3] = 21 * 131.0;
    inv::InvStMeans on2 = on;
    on2[3] = off2[3] + 2620;
    const SelfTestResult r2 = inv::inv_self_test_result("mpu6500", off2, on2, codes, codes);
    for (const auto& c : r2.checks) {
        if (c.name == "gyro_x_offset") {
            EXPECT_FALSE(c.passed);
        }
    }
}

}  // namespace
}  // namespace imud
