// BNO055 core through chip_table's "bno055" row against the register model.
#include <cmath>

#include <gtest/gtest.h>

#include "devices/chips/bosch/bno055.hpp"
#include "devices/chips/bosch/bno055_regs.hpp"
#include "devices/chips/chip_driver.hpp"
#include "devices/chips/chip_scan.hpp"
#include "tests/chip_models/bno055_model.hpp"

namespace imud {
namespace {

using models::ModelBus;
using Opts = std::map<std::string, std::string>;

struct BnoRig {
    explicit BnoRig(Opts options = {}) {
        const auto& e = chips::find_chip("bno055");
        auto b = std::make_unique<ModelBus>(chip, "i2c-1@0x28", e.i2c_quirks, 32);
        bus = b.get();
        chips::ChipArgs args;
        args.bus = std::move(b);
        args.options = std::move(options);
        drv = e.make(std::move(args));
    }
    Sample read_one() {
        std::vector<Sample> out;
        EXPECT_EQ(drv->read(out).samples, 1u);
        return out.at(0);
    }
    models::Bno055Model chip;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::ChipDriver> drv;
};

const Vec3d kAcc{0.5, -0.25, 9.81}, kGyr{0.1, -0.2, 0.05}, kMag{20, -5, -40};

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(Bno055, TableRow) {
    const auto& e = chips::find_chip("bno055");
    EXPECT_EQ(e.default_i2c_address, 0x28);
    EXPECT_EQ(std::string(e.option_keys[0]), "mode");
}

TEST(Bno055, ProbeConfiguresInConfigModeThenAmg) {
    BnoRig rig;
    rig.drv->probe();
    EXPECT_EQ(rig.drv->model(), "bno055");
    EXPECT_TRUE(rig.drv->has_mag());
    EXPECT_EQ(rig.chip.mode(), chips::bno055::kModeAmg);
    EXPECT_EQ(rig.chip.modes, (std::vector<std::uint8_t>{chips::bno055::kModeAmg}));
    EXPECT_EQ(rig.chip.peek(0x3b), 0x02);  // m/s², rad/s, Windows orientation
    EXPECT_EQ(rig.chip.early_writes, 0);
    EXPECT_EQ(rig.chip.refused_writes, 0);
    EXPECT_TRUE(rig.drv->take_warnings().empty());
    EXPECT_TRUE(rig.drv->saved_state().empty());
}

TEST(Bno055, ProbeFromPageOneAndFromAnotherMode) {
    BnoRig rig;
    rig.chip.enforce_timing = false;
    rig.chip.write(0x3d, chips::bno055::kModeNdof);  // left running by a previous user
    rig.chip.write(0x07, 1);
    rig.chip.enforce_timing = true;
    rig.drv->probe();
    EXPECT_EQ(rig.chip.mode(), chips::bno055::kModeAmg);
    EXPECT_EQ(rig.chip.peek(0x3b), 0x02);  // written in CONFIG mode, so taken
    EXPECT_EQ(rig.chip.refused_writes, 0);
}

TEST(Bno055, WrongChipIdIsNamed) {
    BnoRig rig;
    rig.chip.chip_id = 0x68;
    const std::string msg = error_of([&] { rig.drv->probe(); });
    EXPECT_NE(msg.find("0x68"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0xa0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("i2c-1@0x28"), std::string::npos) << msg;
}

TEST(Bno055, AFailedSelfTestIsAWarningNamingThePart) {
    BnoRig rig;
    rig.chip.st_result = 0x0b;  // gyroscope failed
    rig.drv->probe();
    const auto w = rig.drv->take_warnings();
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("gyroscope"), std::string::npos) << w[0];
    EXPECT_EQ(w[0].find("accelerometer"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("0x0b"), std::string::npos) << w[0];
    EXPECT_EQ(rig.chip.mode(), chips::bno055::kModeAmg);  // still runs
}

TEST(Bno055, BadModeOptionAndSpiRefused) {
    EXPECT_NE(error_of([] {
                  BnoRig rig(Opts{{"mode", "imu"}});
              }).find("amg or ndof"),
              std::string::npos);
    models::Bno055Model chip;
    chips::ChipArgs args;
    args.bus = std::make_unique<ModelBus>(chip, "spidev0.0");
    args.spi = true;
    EXPECT_THROW(chips::find_chip("bno055").make(std::move(args)), DeviceError);
}

TEST(Bno055, AmgReadsScaledDataWithinHalfLsb) {
    BnoRig rig;
    rig.drv->probe();
    rig.chip.set_readings(kAcc, kGyr, kMag, 27, {1, 0, 0, 0});
    const std::size_t before = rig.bus->transfers.size();
    const Sample s = rig.read_one();
    // One 51-byte burst, split by the 32-byte bus: two transfers, nothing written.
    ASSERT_EQ(rig.bus->transfers.size(), before + 2);
    EXPECT_EQ(rig.bus->transfers[before].reg, 0x08);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(s.acc[i], kAcc[i], 0.5 / 100);
        EXPECT_NEAR(s.gyr[i], kGyr[i], 0.5 / 900);
        EXPECT_NEAR(s.mag[i], kMag[i], 0.5 / 16);
    }
    EXPECT_DOUBLE_EQ(s.temp_c, 27);
    EXPECT_TRUE(s.has(kHasMag));
    EXPECT_FALSE(s.has(kHasDevQuat));  // AMG: no fusion
    // The same magnetometer reading again is not fresh.
    EXPECT_FALSE(rig.read_one().has(kHasMag));
}

TEST(Bno055, NdofPassesTheChipsQuaternion) {
    BnoRig rig(Opts{{"mode", "ndof"}});
    rig.drv->probe();
    EXPECT_EQ(rig.chip.mode(), chips::bno055::kModeNdof);
    const double h = std::sqrt(0.5);
    rig.chip.set_readings(kAcc, kGyr, kMag, 25, {h, 0, 0, h});
    const Sample s = rig.read_one();
    ASSERT_TRUE(s.has(kHasDevQuat));
    EXPECT_NEAR(s.dev_quat[0], h, 0.5 / 16384);
    EXPECT_NEAR(s.dev_quat[3], h, 0.5 / 16384);
    EXPECT_NEAR(s.dev_quat[1], 0, 1e-12);
    EXPECT_EQ(rig.drv->stats().at("sys_status"), 5u);  // fusion running
}

TEST(Bno055, ModeControlSwitchesThroughConfig) {
    BnoRig rig;
    rig.drv->probe();
    rig.drv->set_control("mode", std::string("ndof"));
    EXPECT_EQ(std::get<std::string>(rig.drv->get_control("mode")), "ndof");
    EXPECT_EQ(rig.chip.modes, (std::vector<std::uint8_t>{0x07, 0x00, 0x0c}));
    EXPECT_EQ(rig.chip.early_writes, 0);
    EXPECT_THROW(rig.drv->set_control("mode", std::string("m4g")), DeviceError);
}

TEST(Bno055, CalibStatInStats) {
    BnoRig rig(Opts{{"mode", "ndof"}});
    rig.drv->probe();
    rig.chip.calib_stat = 0b11'10'01'00;  // sys 3, gyr 2, acc 1, mag 0
    rig.read_one();
    const auto st = rig.drv->stats();
    EXPECT_EQ(st.at("calib_sys"), 3u);
    EXPECT_EQ(st.at("calib_gyr"), 2u);
    EXPECT_EQ(st.at("calib_acc"), 1u);
    EXPECT_EQ(st.at("calib_mag"), 0u);
    EXPECT_EQ(st.at("profile_reads"), 0u);
}

std::array<std::uint8_t, 22> test_profile() {
    std::array<std::uint8_t, 22> p{};
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>(0x10 + 3 * i);
    return p;
}

TEST(Bno055, FullyCalibratedProfileIsReadOnceInConfigMode) {
    BnoRig rig(Opts{{"mode", "ndof"}});
    rig.drv->probe();
    // The chip's own calibration, put there as its fusion would (the model needs CONFIG).
    const auto p = test_profile();
    rig.chip.enforce_timing = false;
    rig.chip.write(0x3d, 0x00);
    for (std::size_t i = 0; i < p.size(); ++i)
        rig.chip.write(static_cast<std::uint8_t>(0x55 + i), p[i]);
    rig.chip.write(0x3d, 0x0c);
    rig.chip.enforce_timing = true;
    rig.chip.modes.clear();
    rig.chip.calib_stat = 0xff;
    rig.read_one();
    rig.read_one();  // still calibrated: not read again
    EXPECT_EQ(rig.drv->stats().at("profile_reads"), 1u);
    EXPECT_EQ(rig.chip.modes, (std::vector<std::uint8_t>{0x00, 0x0c}));
    EXPECT_EQ(rig.drv->saved_state(), chips::bno055_profile_text(p.data()));
    EXPECT_EQ(rig.chip.early_writes, 0);
}

TEST(Bno055, RestoredProfileIsWrittenInConfigModeBeforeTheOperatingMode) {
    const auto p = test_profile();
    BnoRig rig(Opts{{"mode", "ndof"}});
    rig.drv->restore_state(chips::bno055_profile_text(p.data()));
    rig.drv->probe();
    ASSERT_EQ(rig.chip.calib_writes.size(), 22u);
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(rig.chip.calib_writes[i].first, 0x55 + i);
        EXPECT_EQ(rig.chip.calib_writes[i].second, p[i]);
        EXPECT_EQ(rig.chip.peek(static_cast<std::uint8_t>(0x55 + i)), p[i]);
    }
    EXPECT_EQ(rig.chip.refused_writes, 0);
    // The profile went in as one burst, after CONFIG and before OPR_MODE = NDOF.
    std::size_t calib_at = 0, ndof_at = 0;
    for (std::size_t i = 0; i < rig.bus->transfers.size(); ++i) {
        const auto& t = rig.bus->transfers[i];
        if (t.write && t.reg == 0x55) calib_at = i;
        if (t.write && t.reg == 0x3d && t.data == std::vector<std::uint8_t>{0x0c}) ndof_at = i;
    }
    EXPECT_GT(calib_at, 0u);
    EXPECT_LT(calib_at, ndof_at);
    EXPECT_EQ(rig.drv->saved_state(), chips::bno055_profile_text(p.data()));  // kept until new
}

TEST(Bno055, ForeignStateTextIsIgnored) {
    BnoRig rig;
    rig.drv->restore_state("bno055-calib:zz");
    rig.drv->restore_state("something else");
    rig.drv->probe();
    EXPECT_TRUE(rig.chip.calib_writes.empty());
    std::array<std::uint8_t, 22> p{};
    EXPECT_FALSE(chips::bno055_profile_parse("bno055-calib:" + std::string(44, 'G'), p.data()));
}

TEST(Bno055, ModelRefusesCalibrationWritesOutsideConfig) {
    models::Bno055Model chip;
    chip.enforce_timing = false;
    chip.write(0x3d, 0x07);
    chip.write(0x55, 0x12);
    EXPECT_EQ(chip.refused_writes, 1);
    EXPECT_EQ(chip.peek(0x55), 0);
    chip.enforce_timing = true;
    chip.write(0x3d, 0x00);
    chip.write(0x3d, 0x07);  // within 19 ms of the switch into CONFIG: ignored
    EXPECT_EQ(chip.early_writes, 1);
    EXPECT_EQ(chip.mode(), 0x00);
}

// The scan finds it by CHIP_ID at both addresses, writes nothing, and misses a chip left on
// page 1 (PAGE_ID cannot be set by a read-only scan).
TEST(Bno055, ScanFindsItByChipIdAt0x28And0x29) {
    models::Bno055Model a, b, paged;
    paged.write(0x07, 1);
    std::map<std::uint8_t, models::Bno055Model*> at{{0x28, &a}, {0x29, &b}};
    auto opener = [&](std::uint8_t addr) -> std::unique_ptr<bus::RegisterBus> {
        const auto it = at.find(addr);
        if (it == at.end()) throw bus::BusError("NACK");
        return std::make_unique<ModelBus>(*it->second, "i2c-1");
    };
    auto hits = chips::scan_i2c(opener);
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_EQ(hits[0].address, 0x28);
    EXPECT_EQ(hits[0].row, "bno055");
    EXPECT_EQ(hits[1].address, 0x29);
    EXPECT_EQ(a.modes.size() + b.modes.size(), 0u);
    EXPECT_EQ(a.peek(0x3d), 0x00);  // still in CONFIG: nothing written
    at = {{0x28, &paged}};
    EXPECT_TRUE(chips::scan_i2c(opener).empty());
}

}  // namespace
}  // namespace imud
