// LIS3MDL, LIS2MDL and MMC5983MA through find_mag(...).make() against their models, and as
// `mag=` companions beside an ICM-42688-P and an LSM6DSOX on the same bus.
#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/icm42688.hpp"
#include "tests/chip_models/icm42688_model.hpp"
#include "tests/chip_models/invensense_mpu_model.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/chip_models/mmc5983ma_model.hpp"
#include "tests/chip_models/st_mag_models.hpp"
#include "tests/chips/mag_test_util.hpp"

namespace imud {
namespace {

using namespace mag_test;
using models::ModelBus;

template <class Model>
struct MagRig {
    explicit MagRig(const char* name) {
        const auto& e = chips::find_mag(name);
        auto b = std::make_unique<ModelBus>(chip, "i2c-1@mag", e.quirks);
        bus = b.get();
        drv = e.make(std::move(b));
    }
    Model chip;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::MagDriver> drv;
};

std::vector<std::pair<std::uint8_t, std::uint8_t>> writes(const std::vector<models::Transfer>& t) {
    std::vector<std::pair<std::uint8_t, std::uint8_t>> w;
    for (const auto& x : t)
        if (x.write) w.emplace_back(x.reg, x.data.at(0));
    return w;
}

using Writes = std::vector<std::pair<std::uint8_t, std::uint8_t>>;

// --- LIS3MDL ---

TEST(MagLis3mdl, Rows) {
    EXPECT_EQ(chips::find_mag("lis3mdl").i2c_address, 0x1e);
    EXPECT_EQ(chips::find_mag("lis3mdl_1c").i2c_address, 0x1c);
    EXPECT_EQ(chips::find_mag("lis3mdl").quirks.burst_flag, 0x80);
}

TEST(MagLis3mdl, ProbeWritesAndReset) {
    MagRig<models::Lis3mdlModel> rig("lis3mdl");
    rig.chip.write(0x21, 0x60);  // ±16 gauss from an earlier user
    rig.chip.write(0x30, 0x00);
    rig.drv->probe();
    EXPECT_EQ(
        writes(rig.bus->transfers),
        (Writes{
            {0x21, 0x04}, {0x20, 0x7c}, {0x21, 0x00}, {0x23, 0x0c}, {0x24, 0x40}, {0x22, 0x00}}));
    EXPECT_EQ(rig.chip.peek(0x30), 0xe8);  // back to its reset value
    EXPECT_DOUBLE_EQ(rig.drv->odr_hz(), 80);
}

TEST(MagLis3mdl, WrongIdNamesBoth) {
    MagRig<models::Lis3mdlModel> rig("lis3mdl");
    rig.chip.who_am_i = 0x40;
    const std::string m = error_of([&] { rig.drv->probe(); });
    EXPECT_NE(m.find("0x40"), std::string::npos) << m;
    EXPECT_NE(m.find("0x3d"), std::string::npos) << m;
    EXPECT_TRUE(writes(rig.bus->transfers).empty());
}

TEST(MagLis3mdl, FieldWithinHalfLsbAndTheBurstFlag) {
    MagRig<models::Lis3mdlModel> rig("lis3mdl");
    rig.drv->probe();
    Vec3d f{};
    EXPECT_FALSE(rig.drv->read(f));
    const Vec3d field = {22.5, -5.25, -41.0};
    rig.chip.advance(1 / 80.0, field);
    rig.bus->transfers.clear();
    ASSERT_TRUE(rig.drv->read(f));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(f[i], field[i], rig.chip.lsb_ut() / 2) << i;
    ASSERT_EQ(rig.bus->transfers.size(), 2u);
    EXPECT_EQ(rig.bus->transfers[1].reg, 0xa8);  // OUT_X_L with the auto-increment bit
    EXPECT_FALSE(rig.drv->read(f));              // ZYXDA cleared
    rig.chip.advance(3 / 80.0, field);           // three sets, two overwritten
    ASSERT_TRUE(rig.drv->read(f));
    EXPECT_EQ(rig.drv->stats().at("overruns"), 1u);
}

// --- LIS2MDL ---

TEST(MagLis2mdl, ProbeWritesAndField) {
    MagRig<models::Lis2mdlModel> rig("lis2mdl");
    EXPECT_EQ(chips::find_mag("lis2mdl").i2c_address, 0x1e);
    rig.chip.write(0x62, 0x08);  // BLE from an earlier user
    rig.drv->probe();
    EXPECT_EQ(writes(rig.bus->transfers),
              (Writes{{0x60, 0x20}, {0x62, 0x10}, {0x61, 0x02}, {0x60, 0x8c}}));
    EXPECT_EQ(rig.chip.peek(0x62), 0x10);
    const Vec3d field = {-12.3, 33.0, 7.7};
    rig.chip.advance(0.01, field);
    Vec3d f{};
    ASSERT_TRUE(rig.drv->read(f));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(f[i], field[i], 0.15 / 2 + 1e-9) << i;
    EXPECT_FALSE(rig.drv->read(f));
}

TEST(MagLis2mdl, WrongIdAndOverrun) {
    {
        MagRig<models::Lis2mdlModel> rig("lis2mdl");
        rig.chip.who_am_i = 0x3d;  // a LIS3MDL at 0x1e
        const std::string m = error_of([&] { rig.drv->probe(); });
        EXPECT_NE(m.find("0x3d"), std::string::npos) << m;
    }
    MagRig<models::Lis2mdlModel> rig("lis2mdl");
    rig.drv->probe();
    rig.chip.advance(0.03, {1, 2, 3});
    Vec3d f{};
    ASSERT_TRUE(rig.drv->read(f));
    EXPECT_EQ(rig.drv->stats().at("overruns"), 1u);
}

TEST(MagLis2mdlModel, OffsetsAreSubtracted) {
    models::Lis2mdlModel m;
    m.write(0x45, 100);   // OFFSET_X = 100 LSB
    m.write(0x60, 0x01);  // single
    m.advance(0.01, {30.0, 0, 0});
    EXPECT_EQ(static_cast<std::int16_t>(m.peek(0x68) | (m.peek(0x69) << 8)), 200 - 100);
    EXPECT_EQ(m.peek(0x60) & 3, 3);  // back to idle
}

// --- MMC5983MA ---

TEST(MagMmc5983ma, ProbeWritesAndField) {
    MagRig<models::Mmc5983maModel> rig("mmc5983ma");
    EXPECT_EQ(chips::find_mag("mmc5983ma").i2c_address, 0x30);
    rig.drv->probe();
    EXPECT_EQ(writes(rig.bus->transfers),
              (Writes{{0x0a, 0x80}, {0x09, 0x08}, {0x0a, 0x00}, {0x09, 0x20}, {0x0b, 0x8c}}));
    EXPECT_EQ(rig.chip.set_pulses, 1u);
    EXPECT_DOUBLE_EQ(rig.drv->odr_hz(), 50);
    Vec3d f{};
    EXPECT_FALSE(rig.drv->read(f));
    const Vec3d field = {25.001, -48.7, 0.003};
    rig.chip.advance(0.02, field);
    rig.bus->transfers.clear();
    ASSERT_TRUE(rig.drv->read(f));
    for (std::size_t i = 0; i < 3; ++i)
        EXPECT_NEAR(f[i], field[i], models::Mmc5983maModel::kLsbUt / 2 + 1e-12) << i;
    ASSERT_EQ(rig.bus->transfers.size(), 3u);
    EXPECT_EQ(rig.bus->transfers[1].data.size(), 7u);
    EXPECT_EQ(writes(rig.bus->transfers), (Writes{{0x08, 0x01}}));  // done bit cleared
    EXPECT_FALSE(rig.drv->read(f));
}

TEST(MagMmc5983ma, WrongProductId) {
    MagRig<models::Mmc5983maModel> rig("mmc5983ma");
    rig.chip.product_id = 0x0c;
    const std::string m = error_of([&] { rig.drv->probe(); });
    EXPECT_NE(m.find("0x0c"), std::string::npos) << m;
    EXPECT_NE(m.find("0x30"), std::string::npos) << m;
}

TEST(MagMmc5983maModel, EighteenBitsAndWriteOnlyControls) {
    models::Mmc5983maModel m;
    EXPECT_EQ(m.read(0x08), 0x10);
    m.advance(0.01, {100.0, -100.0, 0});  // ±1 gauss
    m.write(0x09, 0x01);                  // TM_M
    EXPECT_EQ(m.read(0x09), 0x00);
    const auto x = (m.read(0) << 10) | (m.read(1) << 2) | (m.read(6) >> 6);
    const auto y = (m.read(2) << 10) | (m.read(3) << 2) | ((m.read(6) >> 4) & 3);
    EXPECT_EQ(x, 131072 + 16384);
    EXPECT_EQ(y, 131072 - 16384);
    EXPECT_EQ(m.read(0x08) & 1, 1);
    m.write(0x08, 0x01);
    EXPECT_EQ(m.read(0x08) & 1, 0);
}

// --- companions on the same bus ---

/// A bus that answers `mag` at its address and `imu` elsewhere: one I2C adapter.
template <class Imu>
chips::ChipArgs shared_bus(Imu& imu, models::AuxChipModel& mag, std::vector<std::uint8_t>& opened,
                           const char* mag_name) {
    chips::ChipArgs a;
    a.bus = std::make_unique<ModelBus>(imu, "i2c-1@0x68");
    a.options = {{"mag", mag_name}};
    a.open_aux = [&mag, &opened](std::uint8_t addr,
                                 bus::BusQuirks q) -> std::unique_ptr<bus::RegisterBus> {
        opened.push_back(addr);
        return std::make_unique<ModelBus>(mag, "i2c-1@aux", q);
    };
    return a;
}

TEST(MagCompanion, Icm42688WithLis3mdl) {
    models::Icm42688Model imu;
    models::Lis3mdlModel mag;
    std::vector<std::uint8_t> opened;
    chips::inv::InvTiming t;
    t.sleep = [](std::chrono::microseconds) {};
    auto drv = chips::make_icm426xx(shared_bus(imu, mag, opened, "lis3mdl"), 0x47, t);
    drv->probe();
    EXPECT_EQ(opened, std::vector<std::uint8_t>{0x1e});
    EXPECT_TRUE(drv->has_mag());
    const Vec3d field = {20, -3, 44};
    std::vector<Sample> out;
    for (int i = 0; i < 50; ++i) {
        imu.advance(0.01, {}, {0, 0, 9.8}, 25);
        mag.advance(0.01, field);
        drv->read(out);
    }
    int n = 0;
    for (const auto& s : out) {
        if (!s.has(kHasMag)) continue;
        ++n;
        for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(s.mag[i], field[i], mag.lsb_ut() / 2);
    }
    EXPECT_EQ(n, 40);  // 80 Hz for 0.5 s: each reading once, polled at every 100 Hz sample
    EXPECT_EQ(drv->stats().at("mag_readings"), static_cast<std::uint64_t>(n));
}

TEST(MagCompanion, Lsm6dsoxWithLis2mdlAndAFailingMag) {
    models::Lsm6dsxModel imu;
    models::Lis2mdlModel mag;
    std::vector<std::uint8_t> opened;
    auto a = shared_bus(imu, mag, opened, "lis2mdl");
    ModelBus* mag_bus = nullptr;
    a.open_aux = [&](std::uint8_t addr, bus::BusQuirks q) -> std::unique_ptr<bus::RegisterBus> {
        opened.push_back(addr);
        auto b = std::make_unique<ModelBus>(mag, "i2c-1@aux", q);
        mag_bus = b.get();
        return b;
    };
    auto drv = chips::find_chip("lsm6dsox").make(std::move(a));
    drv->probe();
    EXPECT_EQ(opened, std::vector<std::uint8_t>{0x1e});
    std::vector<Sample> out;
    imu.advance(0.1, {}, {0, 0, 9.8}, 25);
    mag.advance(0.1, {1, 2, 3});
    drv->read(out);
    EXPECT_TRUE(out.back().has(kHasMag));
    mag_bus->fail = true;
    out.clear();
    imu.advance(0.1, {}, {0, 0, 9.8}, 25);
    drv->read(out);
    EXPECT_FALSE(out.empty());  // the IMU keeps going
    EXPECT_EQ(drv->stats().at("mag_errors"), 1u);
}

TEST(MagCompanion, SpiHasNoSameBusMagnetometer) {
    models::Lsm6dsxModel imu;
    chips::ChipArgs a;
    a.bus = std::make_unique<ModelBus>(imu, "spidev0.0", bus::BusQuirks{0x80, 0});
    a.spi = true;
    a.options = {{"mag", "lis3mdl"}};
    auto drv = chips::find_chip("lsm6dsox").make(std::move(a));
    const std::string m = error_of([&] { drv->probe(); });
    EXPECT_NE(m.find("mag=lis3mdl"), std::string::npos) << m;
}

TEST(MagCompanion, Mmc5983maBehindAnMpu6050Bypass) {
    models::Mmc5983maModel mmc;
    models::InvMpuModel mpu(models::InvMpuModelChip::mpu6050);
    mpu.attach_aux(0x30, mmc);
    chips::ChipArgs a;
    a.bus = std::make_unique<ModelBus>(mpu, "i2c-1@0x68");
    a.options = {{"mag", "mmc5983ma"}};
    a.open_aux = [&mpu](std::uint8_t addr, bus::BusQuirks q) -> std::unique_ptr<bus::RegisterBus> {
        return std::make_unique<ModelBus>(mpu.bypass_port(addr), "i2c-1@aux", q);
    };
    auto drv = chips::find_chip("mpu6050").make(std::move(a));
    drv->probe();
    const Vec3d field = {10, 20, -30};
    std::vector<Sample> out;
    for (int i = 0; i < 30; ++i) {
        mpu.advance(0.01, {}, {0, 0, 9.80665}, {10, 20, -30}, 25);
        drv->read(out);
    }
    int n = 0;
    for (const auto& s : out)
        if (s.has(kHasMag)) {
            ++n;
            for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(s.mag[i], field[i], 0.01);
        }
    EXPECT_GE(n, 10);
}

}  // namespace
}  // namespace imud
