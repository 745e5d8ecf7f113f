// LSM6DSO-family self-test (devices/chips/st/lsm6dsx_selftest.*) against the register model's
// self-test force.
#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/st/lsm6dsx.hpp"
#include "devices/chips/st/lsm6dsx_selftest.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/chips/mag_test_util.hpp"

namespace imud {
namespace {

using models::Lsm6dsxModel;
using models::ModelBus;

struct StRig {
    explicit StRig(const char* variant = "lsm6dsox") {
        auto b = std::make_unique<ModelBus>(chip, "i2c-1@0x6a");
        bus = b.get();
        chips::ChipArgs a;
        a.bus = std::move(b);
        a.options = {{"self_test", "1"}};
        // At rest, level: 1 g on z. The waits run the model.
        drv = chips::make_lsm6dsx(std::move(a), variant, [this](std::chrono::microseconds d) {
            chip.advance(std::chrono::duration<double>(d).count(), {0.01, 0, 0}, {0, 0, 9.80665},
                         25);
        });
    }
    Lsm6dsxModel chip;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::ChipDriver> drv;
};

TEST(StLsm6dsxSelfTest, PassesAtRestAndLeavesTheChipConfigured) {
    StRig rig;
    rig.drv->probe();
    EXPECT_EQ(rig.drv->stats().at("self_test"), 1u);
    std::vector<std::uint8_t> ctrl5;
    for (const auto& t : rig.bus->transfers)
        if (t.write && t.reg == 0x14) ctrl5.push_back(t.data.at(0));
    EXPECT_EQ(ctrl5, (std::vector<std::uint8_t>{0x01, 0x00, 0x04, 0x00}));
    EXPECT_EQ(rig.chip.peek(0x14), 0x00);
    EXPECT_EQ(rig.chip.peek(0x10), 0x48);  // the normal configuration follows
    EXPECT_EQ(rig.chip.peek(0x11), 0x44);
}

TEST(StLsm6dsxSelfTest, AWeakOrMissingResponseIsAProbeError) {
    {
        StRig rig;
        rig.chip.st_accel_mg = 30;  // below 50 mg
        const std::string m = mag_test::error_of([&] { rig.drv->probe(); });
        EXPECT_NE(m.find("self-test failed"), std::string::npos) << m;
        EXPECT_NE(m.find("accel x response 30 mg outside 50..1700"), std::string::npos) << m;
        EXPECT_EQ(m.find("gyro"), std::string::npos) << m;
        EXPECT_EQ(rig.drv->stats().at("self_test"), 2u);
    }
    {
        StRig rig("ism330dhcx");
        rig.chip.who_am_i = 0x6b;
        rig.chip.st_gyro_dps = 800;  // above 700 dps
        const std::string m = mag_test::error_of([&] { rig.drv->probe(); });
        EXPECT_NE(m.find("gyro z response 800 dps outside 150..700"), std::string::npos) << m;
    }
}

TEST(StLsm6dsxSelfTest, VerdictLimits) {
    namespace sx = chips::lsm6dsx;
    // 0.122 mg and 0.070 dps per LSB.
    const sx::StMeans off = {0, 0, 8197, 0, 0, 0};
    sx::StMeans on = {410, 13934, 8197 + 410, 2143, 9999, 4286};  // 50 1700 50 mg, 150 700 300
    EXPECT_EQ(sx::self_test_verdict(off, on), "");
    on[0] = 400;    // 48.8 mg
    on[4] = 10001;  // 700.07 dps
    const std::string v = sx::self_test_verdict(off, on);
    EXPECT_NE(v.find("accel x"), std::string::npos) << v;
    EXPECT_NE(v.find("gyro y"), std::string::npos) << v;
    EXPECT_EQ(v.find("accel y"), std::string::npos) << v;
}

TEST(StLsm6dsxSelfTest, OptionValues) {
    Lsm6dsxModel chip;
    chips::ChipArgs a;
    a.bus = std::make_unique<ModelBus>(chip, "i2c-1@0x6a");
    a.options = {{"self_test", "yes"}};
    EXPECT_NE(mag_test::error_of([&] {
                  chips::find_chip("lsm6dso").make(std::move(a));
              }).find("expected 0 or 1"),
              std::string::npos);
}

}  // namespace
}  // namespace imud
