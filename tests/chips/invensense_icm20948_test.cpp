// ICM-20948 core against its model: identity, reset, bank switching seen in the transfers,
// controls, scaling, temperature, FIFO overflow, AK09916 through the bypass and the I2C master.
#include <gtest/gtest.h>

#include "devices/chips/invensense/icm20948.hpp"
#include "devices/units.hpp"
#include "tests/chip_models/invensense_icm20948_model.hpp"
#include "tests/chips/invensense_test_util.hpp"

namespace imud {
namespace {

using chips::inv::Icm20948;
using models::Icm20948Model;
using models::ModelBus;
using testing_inv::FakeClock;
using testing_inv::model_args;
using testing_inv::writes_to;

constexpr double kD2R = 3.14159265358979323846 / 180.0;
const Vec3d kGyr{0.3, -0.6, 1.2};
const Vec3d kAcc{-1.5, 3.0, 9.0};
const Vec3d kField{12.0, -30.0, 45.0};

struct Rig {
    explicit Rig(bool spi, std::map<std::string, std::string> opt = {}, bool aux = true) {
        auto a = model_args(model, &bus, spi);
        a.options = std::move(opt);
        if (!spi && aux)
            a.open_aux = [this](std::uint8_t,
                                bus::BusQuirks q) -> std::unique_ptr<bus::RegisterBus> {
                auto b = std::make_unique<ModelBus>(model.bypass_port(), "i2c-1@0x0c", q);
                aux_bus = b.get();
                return b;
            };
        core = std::make_unique<Icm20948>(std::move(a), clock.timing());
    }
    Icm20948Model model;
    ModelBus* bus = nullptr;
    ModelBus* aux_bus = nullptr;
    FakeClock clock;
    std::unique_ptr<Icm20948> core;
};

void expect_imu(const Sample& s, double alsb = 8192, double glsb = 32.8) {
    ASSERT_TRUE(s.has(kHasAcc) && s.has(kHasGyr) && s.has(kHasTemp));
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(s.acc[i], kAcc[i], kStandardGravity / alsb);
        EXPECT_NEAR(s.gyr[i], kGyr[i], kD2R / glsb);
    }
}

TEST(Icm20948, WhoAmIRightAndWrong) {
    Rig r(false, {{"mag", "none"}});
    r.core->probe();
    EXPECT_EQ(r.core->model(), "icm20948");
    Rig bad(false);
    bad.model.write(0x7f, 0x00);
    // A different chip on the address: an MPU-9250 answers 0x71 at its register 0x75, but at
    // 0x00 (the ICM's WHO_AM_I) it reads 0 — model that with a liar.
    struct Liar : models::RegisterModel {
        std::uint8_t read(std::uint8_t) override { return 0x71; }
        void write(std::uint8_t, std::uint8_t) override {}
    } liar;
    ModelBus* b = nullptr;
    Icm20948 other(model_args(liar, &b));
    try {
        other.probe();
        FAIL();
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("found WHO_AM_I 0x71, expected 0xea (icm20948)"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Icm20948, ResetWakesFromSleep) {
    Rig r(false, {{"mag", "none"}});
    r.model.reset_busy_reads = 3;
    r.core->probe();
    EXPECT_EQ(r.model.peek(0, 0x06), 0x01);  // awake, auto clock
    const auto w = writes_to(r.bus->transfers, 0x06);
    ASSERT_GE(w.size(), 2u);
    EXPECT_EQ(w[0], std::vector<std::uint8_t>{0x80});
    EXPECT_EQ(w[1], std::vector<std::uint8_t>{0x01});
}

TEST(Icm20948, BankSwitchingIsSeenAndCached) {
    Rig r(false, {{"mag", "none"}});
    r.core->probe();
    const auto& t = r.bus->transfers;
    std::uint8_t bank = 0xff;
    int bank_writes = 0;
    for (const auto& x : t) {
        if (x.write && x.reg == 0x7f) {
            ASSERT_EQ(x.data.size(), 1u);
            EXPECT_NE(x.data[0] >> 4, bank) << "bank written again without a change";
            bank = static_cast<std::uint8_t>(x.data[0] >> 4);
            ++bank_writes;
            continue;
        }
        // Config registers of bank 2 only while bank 2 is selected.
        if (x.write && (x.reg == 0x01 || x.reg == 0x14) && bank == 2) {
            EXPECT_EQ(x.data[0] & 1, 1);  // FCHOICE kept on
        }
        if (x.reg == 0x00 && !x.write) {
            EXPECT_EQ(bank == 0xff ? 0 : bank, 0);  // WHO_AM_I in bank 0
        }
    }
    EXPECT_GE(bank_writes, 3);  // 0 for reset, 2 for config, 0 again
    EXPECT_LE(bank_writes, 8);
    EXPECT_EQ(bank, r.model.bank());
    // A read afterwards needs bank 0 and is already there: no REG_BANK_SEL write.
    r.model.advance(0.02, kGyr, kAcc, kField, 25.0);
    r.bus->transfers.clear();
    std::vector<Sample> out;
    r.core->read(out);
    EXPECT_TRUE(writes_to(r.bus->transfers, 0x7f).empty());
}

TEST(Icm20948, ControlsWriteBank2) {
    Rig r(false, {{"mag", "none"}});
    r.core->probe();
    r.core->set_control("odr", 225.0);
    EXPECT_EQ(r.model.peek(2, 0x00), 4);  // 1125/(1+4)
    EXPECT_EQ(r.model.peek(2, 0x11), 4);  // ACCEL_SMPLRT_DIV_2 follows
    EXPECT_EQ(r.model.peek(2, 0x10), 0);
    EXPECT_DOUBLE_EQ(r.model.odr_hz(), 225.0);
    r.core->set_control("gyro_range", std::string("2000"));
    EXPECT_EQ(r.model.peek(2, 0x01), (3 << 3) | (3 << 1) | 1);
    r.core->set_control("accel_range", std::string("16"));
    r.core->set_control("dlpf", std::string("24"));
    EXPECT_EQ(r.model.peek(2, 0x14), (4 << 3) | (3 << 1) | 1);
    EXPECT_EQ(std::get<std::string>(r.core->get_control("dlpf")), "24");
    EXPECT_THROW(r.core->set_control("dlpf", std::string("41")), DeviceError);
}

TEST(Icm20948, ScalingAndTemperatureThroughTheFifo) {
    Rig r(false, {{"mag", "none"}});
    r.core->probe();
    r.model.advance(0.1, kGyr, kAcc, {}, 33.3);
    std::vector<Sample> out;
    const auto res = r.core->read(out);
    EXPECT_EQ(res.samples, 10u);  // 102.3 Hz
    ASSERT_FALSE(out.empty());
    for (const auto& s : out) {
        expect_imu(s);
        EXPECT_NEAR(s.temp_c, 33.3, 0.5 / 333.87 + 1e-9);
    }
}

TEST(Icm20948, FifoOverflowResetsAndReports) {
    Rig r(false, {{"mag", "none"}});
    r.core->probe();
    r.model.advance(0.5, kGyr, kAcc, {}, 25.0);  // 51 records × 14 > 512
    std::vector<Sample> out;
    const auto res = r.core->read(out);
    EXPECT_TRUE(res.fifo_overflow);
    EXPECT_EQ(r.model.fifo_bytes(), 0u);
    // FIFO_RST asserted and released.
    const auto w = writes_to(r.bus->transfers, 0x68);
    ASSERT_GE(w.size(), 2u);
    EXPECT_EQ(w[w.size() - 2], std::vector<std::uint8_t>{0x1f});
    EXPECT_EQ(w.back(), std::vector<std::uint8_t>{0x00});
    r.model.advance(0.03, kGyr, kAcc, {}, 25.0);
    EXPECT_EQ(r.core->read(out).samples, 3u);
}

TEST(Icm20948, Ak09916ThroughTheBypass) {
    Rig r(false, {{"fifo", "0"}});
    r.core->probe();
    EXPECT_EQ(r.core->mag_path(), Icm20948::MagPath::aux);
    EXPECT_EQ(r.model.ak.mode(), 0x08);
    r.model.advance(0.02, kGyr, kAcc, kField, 25.0);  // the first mag reading is at 10 ms
    std::vector<Sample> out;
    ASSERT_EQ(r.core->read(out).samples, 1u);
    expect_imu(out[0]);
    ASSERT_TRUE(out[0].has(kHasMag));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(out[0].mag[i], kField[i], 0.15);
    // On the die y and z are inverted.
    const auto hy = static_cast<std::int16_t>(r.model.ak.peek(0x13) | (r.model.ak.peek(0x14) << 8));
    EXPECT_NEAR(hy * 0.15, -kField[1], 0.15);
}

TEST(Icm20948, Ak09916ThroughTheMasterOnSpi) {
    Rig r(true);
    r.core->probe();
    EXPECT_EQ(r.core->mag_path(), Icm20948::MagPath::master);
    EXPECT_EQ(r.core->record_size(), 23u);
    EXPECT_EQ(r.model.peek(3, 0x03), 0x8c);
    EXPECT_EQ(r.model.peek(3, 0x04), 0x10);
    EXPECT_EQ(r.model.peek(3, 0x05), 0x89);
    EXPECT_EQ(r.model.peek(0, 0x03) & 0x70, 0x70);  // FIFO_EN | I2C_MST_EN | I2C_IF_DIS
    r.model.advance(0.1, kGyr, kAcc, kField, 25.0);
    std::vector<Sample> out;
    EXPECT_EQ(r.core->read(out).samples, 10u);
    int with_mag = 0;
    for (const auto& s : out) {
        expect_imu(s);
        if (!s.has(kHasMag)) continue;
        ++with_mag;
        for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(s.mag[i], kField[i], 0.15);
    }
    EXPECT_GE(with_mag, 9);  // 100 Hz mag under a 102.3 Hz IMU
}

TEST(Icm20948, Ak09916OverflowDropped) {
    Rig r(true, {{"fifo", "0"}});
    r.core->probe();
    r.model.advance(0.02, kGyr, kAcc, {4000.0, 500.0, 500.0}, 25.0);  // sample 2 sees it
    std::vector<Sample> out;
    ASSERT_EQ(r.core->read(out).samples, 1u);
    EXPECT_FALSE(out[0].has(kHasMag));
    EXPECT_EQ(r.core->stats().at("mag_overflows"), 1u);
}

}  // namespace
}  // namespace imud
