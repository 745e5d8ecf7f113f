// The run-time self-tests (ChipDriver::self_test, what ?SELFTEST runs) of the LSM9DS1
// (devices/chips/st/lsm9ds1_selftest.*), and of the ICM-42688 and LSM6DSO family, whose
// probe-time self-tests (self_test=1) they share: pass on a healthy model, fail the axis a
// weak or too strong model answers on, and stream on as configured afterwards.
#include <chrono>

#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/icm42688.hpp"
#include "devices/chips/st/lsm6dsx.hpp"
#include "devices/chips/st/lsm9ds1.hpp"
#include "devices/chips/st/lsm9ds1_selftest.hpp"
#include "devices/units.hpp"
#include "tests/chip_models/icm42688_model.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/chip_models/lsm9ds1_model.hpp"
#include "tests/chips/invensense_test_util.hpp"

namespace imud {
namespace {

using models::ModelBus;

const Vec3d kRtLevel{0, 0, kStandardGravity};

bool rt_passed(const SelfTestResult& r, const std::string& name) {
    for (const auto& c : r.checks)
        if (c.name == name) return c.passed;
    throw std::runtime_error("no check " + name);
}

struct Lsm9Rig {
    Lsm9Rig() {
        chips::ChipArgs a;
        a.bus = std::make_unique<ModelBus>(chip.ag, "i2c-1@0x6b");
        a.open_aux = [this](std::uint8_t, bus::BusQuirks q) -> std::unique_ptr<bus::RegisterBus> {
            return std::make_unique<ModelBus>(chip.mag, "i2c-1@0x1e", q);
        };
        drv = chips::make_lsm9ds1(std::move(a), [this](std::chrono::microseconds d) {
            chip.advance(std::chrono::duration<double>(d).count(), {0.001, 0, 0}, kRtLevel,
                         {20, 0, 40}, 25);
        });
    }
    models::Lsm9ds1Model chip;
    std::unique_ptr<chips::ChipDriver> drv;
};

TEST(Lsm9ds1SelfTest, AHealthyChipPassesAndIsConfiguredAgain) {
    Lsm9Rig rig;
    rig.drv->probe();
    const std::uint8_t g1 = rig.chip.ag.peek(0x10), xl6 = rig.chip.ag.peek(0x20);
    const SelfTestResult r = rig.drv->self_test();
    EXPECT_EQ(r.chip, "lsm9ds1");
    ASSERT_EQ(r.checks.size(), 6u);
    EXPECT_TRUE(r.passed());
    EXPECT_NEAR(r.checks[0].value, 600, 2);  // accel x [mg]: the model's force
    EXPECT_NEAR(r.checks[4].value, 450, 1);  // gyro y [dps]
    EXPECT_EQ(rig.chip.ag.peek(0x24), 0);    // CTRL_REG10: the force off
    EXPECT_EQ(rig.chip.ag.peek(0x10), g1);   // the configuration is back
    EXPECT_EQ(rig.chip.ag.peek(0x20), xl6);
    EXPECT_EQ(rig.chip.ag.peek(0x2e) & 0xe0, 0xc0);  // FIFO continuous again
    rig.chip.advance(0.1, {}, kRtLevel, {}, 25);
    std::vector<Sample> out;
    rig.drv->read(out);
    ASSERT_FALSE(out.empty());
    EXPECT_NEAR(out.back().acc[2], kStandardGravity, 0.01);
}

TEST(Lsm9ds1SelfTest, OutsideTheLimitsFailsThatAxis) {
    Lsm9Rig rig;
    rig.chip.ag.st_accel_mg[1] = 40;   // below 70 mg
    rig.chip.ag.st_gyro_dps[2] = 900;  // above 800 dps
    rig.drv->probe();
    const SelfTestResult r = rig.drv->self_test();
    EXPECT_FALSE(r.passed());
    EXPECT_FALSE(rt_passed(r, "accel_y"));
    EXPECT_FALSE(rt_passed(r, "gyro_z"));
    EXPECT_TRUE(rt_passed(r, "accel_x"));
    EXPECT_TRUE(rt_passed(r, "gyro_x"));
}

TEST(Lsm9ds1SelfTest, VerdictLimits) {
    namespace l9 = chips::lsm9ds1;
    // 0.061 mg and 0.070 dps per LSB: 70 mg = 1147.5 LSB, 800 dps = 11428.6 LSB.
    const l9::St9Means off{0, 0, 16393, 0, 0, 0};
    const l9::St9Means on{1148, -1148, 16393 + 24600, 2858, 11428, 11430};
    const SelfTestResult r = l9::lsm9ds1_self_test_result(off, on);
    EXPECT_TRUE(rt_passed(r, "accel_x"));
    EXPECT_TRUE(rt_passed(r, "accel_y"));   // |Δ|: the sign does not matter
    EXPECT_FALSE(rt_passed(r, "accel_z"));  // 1500.6 mg
    EXPECT_TRUE(rt_passed(r, "gyro_x"));
    EXPECT_TRUE(rt_passed(r, "gyro_y"));
    EXPECT_FALSE(rt_passed(r, "gyro_z"));
}

struct Lsm6Rig {
    Lsm6Rig() {
        chips::ChipArgs a;
        a.bus = std::make_unique<ModelBus>(chip, "i2c-1@0x6a");
        drv = chips::make_lsm6dsx(std::move(a), "lsm6dso", [this](std::chrono::microseconds d) {
            chip.advance(std::chrono::duration<double>(d).count(), {0.01, 0, 0}, kRtLevel, 25);
        });
    }
    models::Lsm6dsxModel chip;
    std::unique_ptr<chips::ChipDriver> drv;
};

TEST(Lsm6dsxRuntimeSelfTest, PassesFailsAndIsConfiguredAgain) {
    Lsm6Rig rig;
    rig.drv->probe();
    const std::uint8_t xl = rig.chip.peek(0x10), g = rig.chip.peek(0x11);
    SelfTestResult r = rig.drv->self_test();
    EXPECT_TRUE(r.passed());
    EXPECT_EQ(r.checks.size(), 6u);
    EXPECT_EQ(rig.chip.peek(0x14), 0x00);
    EXPECT_EQ(rig.chip.peek(0x10), xl);
    EXPECT_EQ(rig.chip.peek(0x11), g);
    rig.chip.st_gyro_dps = 100;  // below 150 dps
    r = rig.drv->self_test();
    EXPECT_FALSE(r.passed());
    EXPECT_FALSE(rt_passed(r, "gyro_x"));
    EXPECT_TRUE(rt_passed(r, "accel_x"));
}

TEST(Icm42688RuntimeSelfTest, PassesFailsAndStreamsOn) {
    models::Icm42688Model chip;
    models::ModelBus* bus = nullptr;
    auto a = testing_inv::model_args(chip, &bus);
    chips::inv::InvTiming t;
    t.sleep = [&chip](std::chrono::microseconds d) {
        chip.advance(std::chrono::duration<double>(d).count(), {}, kRtLevel, 25);
    };
    auto drv = chips::make_icm426xx(std::move(a), chips::kIcm42688WhoAmI, t);
    drv->probe();
    const std::uint8_t pwr = chip.peek(0, 0x4e);
    SelfTestResult r = drv->self_test();
    EXPECT_EQ(r.chip, "icm42688");
    EXPECT_EQ(r.checks.size(), 9u);
    EXPECT_TRUE(r.passed());
    EXPECT_EQ(chip.peek(0, 0x70), 0x00);  // SELF_TEST_CONFIG off
    EXPECT_EQ(chip.peek(0, 0x4e), pwr);   // sensors on again
    chip.advance(0.1, {}, kRtLevel, 25);
    std::vector<Sample> out;
    drv->read(out);
    EXPECT_EQ(drv->stats().at("fifo_overflows"), 0u);
    ASSERT_FALSE(out.empty());
    EXPECT_NEAR(out.back().acc[2], kStandardGravity, 0.01);
    chip.self_test_scale = 0.3;
    r = drv->self_test();
    EXPECT_FALSE(r.passed());
    EXPECT_FALSE(rt_passed(r, "gyro_x"));
    EXPECT_TRUE(rt_passed(r, "gyro_x_offset"));
}

}  // namespace
}  // namespace imud
