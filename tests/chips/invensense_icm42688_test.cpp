// ICM-42688-P / ICM-42605 core against the register model (tests/chip_models/icm42688_model.*).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/icm42688.hpp"
#include "devices/chips/invensense/icm42688_regs.hpp"
#include "devices/chips/invensense/icm42688_selftest.hpp"
#include "tests/chip_models/icm42688_model.hpp"
#include "tests/chips/invensense_test_util.hpp"

namespace imud {
namespace {

using models::Icm42688Model;
using models::ModelBus;
using testing_inv::FakeClock;
using testing_inv::model_args;
using testing_inv::writes_to;
using Opts = std::map<std::string, std::string>;

struct IcmRig {
    explicit IcmRig(Opts opts = {}, bool spi = false, std::size_t max_burst = 4096,
                    std::uint8_t expect = chips::kIcm42688WhoAmI) {
        auto a = model_args(chip, &bus, spi, max_burst);
        a.options = std::move(opts);
        drv = chips::make_icm426xx(std::move(a), expect, clock.timing());
    }
    /// Runs `n` sample periods of a constant motion, then reads once.
    std::vector<Sample> run(int n, const Vec3d& gyr, const Vec3d& acc, double temp = 31.0) {
        chip.advance(n / drv->odr_hz(), gyr, acc, temp);
        std::vector<Sample> out;
        drv->read(out);
        return out;
    }
    Icm42688Model chip;
    ModelBus* bus = nullptr;
    FakeClock clock;
    std::unique_ptr<chips::ChipDriver> drv;
};

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Icm42688, TableRows) {
    for (const char* name : {"icm42688", "icm42605"}) {
        const auto& e = chips::find_chip(name);
        EXPECT_EQ(e.default_i2c_address, 0x68) << name;
        EXPECT_EQ(e.spi_quirks.read_flag, 0x80) << name;
        EXPECT_EQ(e.i2c_quirks.burst_flag, 0x00) << name;
    }
}

TEST(Icm42688, ProbeWritesByteForByte) {
    IcmRig rig;
    rig.drv->probe();
    EXPECT_EQ(rig.drv->model(), "icm42688");
    std::vector<std::pair<std::uint8_t, std::uint8_t>> w;
    for (const auto& t : rig.bus->transfers)
        if (t.write) w.emplace_back(t.reg, t.data.at(0));
    const std::vector<std::pair<std::uint8_t, std::uint8_t>> want = {
        {0x76, 0x00},  // REG_BANK_SEL
        {0x11, 0x01},  // DEVICE_CONFIG SOFT_RESET
        {0x4c, 0x32},  // INTF_CONFIG0: big-endian, bytes, SPI off
        {0x14, 0x03},  // INT1 push-pull active high
        {0x64, 0x00},  // INT_ASYNC_RESET cleared
        {0x65, 0x0a},  // DRDY + FIFO_FULL on INT1
        {0x4f, 0x28},  // GYRO_CONFIG0: ±1000 dps, 100 Hz
        {0x50, 0x48},  // ACCEL_CONFIG0: ±4 g, 100 Hz
        {0x52, 0x11},  // UI filters
        {0x76, 0x01},  // bank 1: gyro anti-alias filter 585 Hz (13, 170, 8)
        {0x0b, 0xa0}, {0x0c, 0x0d}, {0x0d, 0xaa}, {0x0e, 0x80},
        {0x76, 0x02},  // bank 2: the accelerometer's, also 585 Hz
        {0x03, 0x1a}, {0x04, 0xaa}, {0x05, 0x80}, {0x76, 0x00},  // back to bank 0
        {0x5f, 0x07},                                            // FIFO_CONFIG1: temp, gyro, accel
        {0x16, 0x40},                                            // stream
        {0x4b, 0x02},                                            // FIFO_FLUSH
        {0x4e, 0x0f},                                            // gyro + accel low noise
    };
    EXPECT_EQ(w, want);
    EXPECT_GE(rig.clock.slept, std::chrono::microseconds(1200));  // 1 ms reset + 200 µs mode
    EXPECT_EQ(rig.chip.peek(0, 0x4e), 0x0f);
}

TEST(Icm42688, ResetClearsWhatWasThere) {
    IcmRig rig;
    rig.chip.write(0x76, 4);     // an earlier user left bank 4 selected
    rig.chip.write(0x77, 0x55);  // with a user offset
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(4, 0x77), 0x00);
    EXPECT_EQ(rig.chip.read(0x76), 0);
    EXPECT_EQ(rig.chip.peek(0, 0x5f), 0x07);
}

TEST(Icm42688, OtherKnownWhoAmIRunsAsFound) {
    IcmRig rig;
    rig.chip.who_am_i = 0x42;
    rig.drv->probe();
    EXPECT_EQ(rig.drv->model(), "icm42605");
    EXPECT_EQ(rig.drv->stats().at("whoami_mismatch"), 1u);
    const auto w = rig.drv->take_warnings();
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("0x42"), std::string::npos) << w[0];
    EXPECT_TRUE(rig.drv->take_warnings().empty());
}

TEST(Icm42688, UnknownWhoAmIIsAnErrorAndNothingIsConfigured) {
    IcmRig rig;
    rig.chip.who_am_i = 0x67;  // ICM-42670-P: another register map
    try {
        rig.drv->probe();
        FAIL() << "no error";
    } catch (const DeviceError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("0x67"), std::string::npos) << m;
        EXPECT_NE(m.find("0x47 (icm42688)"), std::string::npos) << m;
        EXPECT_NE(m.find("i2c-1@0x68"), std::string::npos) << m;
    }
    EXPECT_EQ(writes_to(rig.bus->transfers, 0x11).size(), 0u);  // no reset sent
}

TEST(Icm42688, Icm42605Row) {
    IcmRig rig({}, false, 4096, chips::kIcm42605WhoAmI);
    rig.chip.who_am_i = 0x42;
    rig.drv->probe();
    EXPECT_EQ(rig.drv->model(), "icm42605");
    EXPECT_EQ(rig.drv->stats().at("whoami_mismatch"), 0u);
}

TEST(Icm42688, SpiDisablesI2cAndSetsTheReadFlag) {
    IcmRig rig({}, true);
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0, 0x4c), 0x33);
    bool who_read = false;
    for (const auto& t : rig.bus->transfers)
        if (!t.write && t.reg == (0x75 | 0x80)) who_read = true;
    EXPECT_TRUE(who_read);
}

TEST(Icm42688, ControlsToRegisters) {
    IcmRig rig(Opts{{"odr", "200"}, {"accel_range", "8"}, {"gyro_range", "500"}, {"dlpf", "10"}});
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0, 0x4f), (2 << 5) | 7);  // ±500 dps, 200 Hz
    EXPECT_EQ(rig.chip.peek(0, 0x50), (1 << 5) | 7);  // ±8 g, 200 Hz
    EXPECT_EQ(rig.chip.peek(0, 0x52), 0x44);
    EXPECT_DOUBLE_EQ(rig.drv->odr_hz(), 200);
    rig.chip.advance(0.05, {}, {0, 0, 9.8}, 25);
    EXPECT_GT(rig.chip.fifo_bytes(), 0u);
    rig.drv->set_control("odr", std::string("1000"));
    EXPECT_EQ(rig.chip.peek(0, 0x4f), (2 << 5) | 6);
    EXPECT_EQ(rig.chip.fifo_bytes(), 0u);  // flushed: those packets were at the old setting
    EXPECT_EQ(std::get<std::string>(rig.drv->get_control("odr")), "1000");
    rig.drv->set_control("gyro_range", std::string("15.625"));
    EXPECT_EQ(rig.chip.peek(0, 0x4f) >> 5, 7);
    EXPECT_THROW(rig.drv->set_control("odr", std::string("300")), DeviceError);
    EXPECT_THROW(IcmRig(Opts{{"fifo", "2"}}), DeviceError);
    EXPECT_THROW(IcmRig(Opts{{"bogus", "1"}}), DeviceError);
    EXPECT_THROW(IcmRig(Opts{{"mag", "nosuchmag"}}), DeviceError);
}

TEST(Icm42688, ScalingAtEveryRange) {
    const Vec3d acc = {1.234, -4.56, 9.1};
    const Vec3d gyr = {0.11, -0.05, 0.2};
    for (const char* g : {"250", "1000", "2000", "15.625"}) {
        for (const char* a : {"2", "4", "8", "16"}) {
            IcmRig rig(Opts{{"gyro_range", g}, {"accel_range", a}});
            rig.drv->probe();
            const double gmax = std::stod(g) * kDeg * 0.9;
            const Vec3d gi = {std::clamp(gyr[0], -gmax, gmax), std::clamp(gyr[1], -gmax, gmax),
                              std::clamp(gyr[2], -gmax, gmax)};
            const Vec3d ai = {acc[0], acc[1], std::min(acc[2], std::stod(a) * 9.80665 * 0.9)};
            const auto out = rig.run(5, gi, ai, 36.6);
            ASSERT_EQ(out.size(), 5u) << g << " " << a;
            for (const auto& s : out) {
                for (std::size_t i = 0; i < 3; ++i) {
                    EXPECT_NEAR(s.gyr[i], gi[i], rig.chip.gyro_lsb() / 2 + 1e-12) << g;
                    EXPECT_NEAR(s.acc[i], ai[i], rig.chip.accel_lsb() / 2 + 1e-12) << a;
                }
                EXPECT_NEAR(s.temp_c, 36.6, 0.5 / 2.07);
                EXPECT_TRUE(s.has(kHasTemp));
            }
        }
    }
}

TEST(Icm42688, FifoBurstsStayOnFifoData) {
    IcmRig rig({}, false, 32);
    rig.drv->probe();
    rig.bus->transfers.clear();
    const auto out = rig.run(10, {0.1, 0.2, 0.3}, {0, 0, 9.80665});
    EXPECT_EQ(out.size(), 10u);
    ASSERT_GE(rig.bus->transfers.size(), 2u);
    EXPECT_EQ(rig.bus->transfers[0].reg, 0x2d);  // INT_STATUS
    EXPECT_EQ(rig.bus->transfers[1].reg, 0x2e);  // FIFO_COUNTH:L
    EXPECT_EQ(rig.bus->transfers[1].data, (std::vector<std::uint8_t>{0x00, 160}));
    std::size_t bytes = 0;
    for (std::size_t i = 2; i < rig.bus->transfers.size(); ++i) {
        EXPECT_EQ(rig.bus->transfers[i].reg, 0x30);
        EXPECT_LE(rig.bus->transfers[i].data.size(), 32u);
        bytes += rig.bus->transfers[i].data.size();
    }
    EXPECT_EQ(bytes, 160u);
    EXPECT_EQ(rig.chip.fifo_bytes(), 0u);
}

TEST(Icm42688, FifoOverflowFlushesAndReports) {
    IcmRig rig;
    rig.drv->probe();
    rig.chip.advance(2.0, {}, {0, 0, 9.8}, 25);  // 200 packets into a 128-packet FIFO
    std::vector<Sample> out;
    const auto r = rig.drv->read(out);
    EXPECT_TRUE(r.fifo_overflow);
    EXPECT_EQ(out.size(), 0u);
    EXPECT_EQ(rig.chip.fifo_bytes(), 0u);
    EXPECT_EQ(rig.drv->stats().at("fifo_overflows"), 1u);
    EXPECT_EQ(rig.run(3, {}, {0, 0, 9.8}).size(), 3u);
}

TEST(Icm42688, StartupPacketsAreDropped) {
    IcmRig rig;
    rig.chip.gyro_startup_s = 0.045;
    rig.drv->probe();
    const auto out = rig.run(10, {0.1, 0, 0}, {0, 0, 9.8});
    EXPECT_EQ(out.size(), 6u);  // 4 periods (40 ms) of -32768 gyro data
    EXPECT_EQ(rig.drv->stats().at("invalid_packets"), 4u);
}

TEST(Icm42688, ForeignPacketShapeFlushes) {
    IcmRig rig;
    rig.drv->probe();
    rig.chip.write(0x5f, 0x05);  // accel-only 8-byte packets: not what the core asked for
    rig.chip.advance(0.04, {}, {0, 0, 9.8}, 25);
    std::vector<Sample> out;
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 0u);
    EXPECT_EQ(rig.drv->stats().at("fifo_bad_headers"), 1u);
    EXPECT_EQ(rig.chip.fifo_bytes(), 0u);
}

TEST(Icm42688, DataRegistersWithoutFifo) {
    IcmRig rig(Opts{{"fifo", "0"}});
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0, 0x16), 0x00);  // bypass
    std::vector<Sample> out;
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 0u);
    EXPECT_EQ(rig.drv->stats().at("not_ready"), 1u);
    rig.bus->transfers.clear();
    rig.chip.advance(0.01, {0.3, -0.2, 0.1}, {1, 2, 9}, 40.0);
    rig.drv->read(out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].gyr[0], 0.3, rig.chip.gyro_lsb() / 2);
    EXPECT_NEAR(out[0].acc[2], 9, rig.chip.accel_lsb() / 2);
    EXPECT_NEAR(out[0].temp_c, 40.0, 0.5 / 132.48);
    ASSERT_EQ(rig.bus->transfers.size(), 2u);
    EXPECT_EQ(rig.bus->transfers[1].reg, 0x1d);
    EXPECT_EQ(rig.bus->transfers[1].data.size(), 14u);
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 1u);  // DATA_RDY was cleared by the read
}

TEST(Icm42688, BankIsWrittenOnlyWhenItChanges) {
    IcmRig rig;
    rig.drv->probe();
    rig.bus->transfers.clear();
    rig.run(3, {}, {0, 0, 9.8});
    rig.run(3, {}, {0, 0, 9.8});
    EXPECT_TRUE(writes_to(rig.bus->transfers, 0x76).empty());  // reads stay in bank 0
    rig.drv->set_control("aaf", std::string("258"));
    // Bank 1, bank 2, and back to 0 for the FIFO flush that follows a control change.
    EXPECT_EQ(writes_to(rig.bus->transfers, 0x76),
              (std::vector<std::vector<std::uint8_t>>{{0x01}, {0x02}, {0x00}}));
    EXPECT_EQ(rig.run(2, {}, {0, 0, 9.8}).size(), 2u);
    EXPECT_EQ(writes_to(rig.bus->transfers, 0x76).size(), 3u);
}

TEST(Icm42688, AntiAliasFilterInBanks1And2) {
    IcmRig rig(Opts{{"aaf", "42"}});
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(1, 0x0b), 0xa0);
    EXPECT_EQ(rig.chip.peek(1, 0x0c), 1);     // GYRO_AAF_DELT
    EXPECT_EQ(rig.chip.peek(1, 0x0d), 1);     // GYRO_AAF_DELTSQR[7:0]
    EXPECT_EQ(rig.chip.peek(1, 0x0e), 0xf0);  // BITSHIFT 15, DELTSQR[11:8] 0
    EXPECT_EQ(rig.chip.peek(2, 0x03), 1 << 1);
    EXPECT_EQ(rig.chip.peek(2, 0x04), 1);
    EXPECT_EQ(rig.chip.peek(2, 0x05), 0xf0);
    rig.drv->set_control("aaf", std::string("1163"));  // the accelerometer's reset setting
    EXPECT_EQ(rig.chip.peek(2, 0x03), 0x30);
    EXPECT_EQ(rig.chip.peek(2, 0x04), 0x40);
    EXPECT_EQ(rig.chip.peek(2, 0x05), 0x62);
    rig.drv->set_control("aaf", std::string("off"));
    EXPECT_EQ(rig.chip.peek(1, 0x0b), 0xa2);   // GYRO_AAF_DIS
    EXPECT_EQ(rig.chip.peek(2, 0x03) & 1, 1);  // ACCEL_AAF_DIS
    EXPECT_EQ(std::get<std::string>(rig.drv->get_control("aaf")), "off");
    EXPECT_EQ(rig.chip.read(0x76), 0);  // the next bank-0 access switched back
    EXPECT_THROW(rig.drv->set_control("aaf", std::string("500")), DeviceError);
    // The ICM-42605 row has no such control (and writes no bank 1/2 register).
    IcmRig r605({}, false, 4096, chips::kIcm42605WhoAmI);
    r605.chip.who_am_i = 0x42;
    r605.drv->probe();
    EXPECT_THROW(r605.drv->get_control("aaf"), DeviceError);
    EXPECT_EQ(writes_to(r605.bus->transfers, 0x76).size(), 1u);
}

/// A rig whose waits let the chip run (still, level): the self-test needs samples.
struct RunningIcmRig {
    explicit RunningIcmRig(Opts opts) {
        auto a = model_args(chip, &bus);
        a.options = std::move(opts);
        chips::inv::InvTiming t;
        t.sleep = [this](std::chrono::microseconds d) {
            chip.advance(static_cast<double>(d.count()) * 1e-6, {}, {0, 0, 9.80665}, 25);
        };
        drv = chips::make_icm426xx(std::move(a), chips::kIcm42688WhoAmI, t);
    }
    Icm42688Model chip;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::ChipDriver> drv;
};

TEST(Icm42688, SelfTestPassesAndReadsTheFactoryCodesInBanks1And2) {
    RunningIcmRig rig(Opts{{"self_test", "1"}});
    rig.drv->probe();
    EXPECT_EQ(rig.drv->stats().at("self_test"), 1u);
    EXPECT_EQ(rig.chip.peek(0, 0x70), 0x00);  // SELF_TEST_CONFIG off again
    EXPECT_EQ(rig.chip.peek(0, 0x4f), 0x28);  // then the normal configuration
    EXPECT_EQ(rig.chip.peek(0, 0x4e), 0x0f);
    EXPECT_EQ(writes_to(rig.bus->transfers, 0x70),
              (std::vector<std::vector<std::uint8_t>>{{0x7f}, {0x00}}));
    bool gyro_codes = false, accel_codes = false;
    std::uint8_t bank = 0;
    for (const auto& t : rig.bus->transfers) {
        if (t.write && t.reg == 0x76) bank = t.data[0];
        if (!t.write && bank == 1 && t.reg == 0x5f && t.data.size() == 3) gyro_codes = true;
        if (!t.write && bank == 2 && t.reg == 0x3b && t.data.size() == 3) accel_codes = true;
    }
    EXPECT_TRUE(gyro_codes);
    EXPECT_TRUE(accel_codes);
    EXPECT_THROW(IcmRig(Opts{{"self_test", "yes"}}), DeviceError);
}

TEST(Icm42688, SelfTestFailsOnAWeakResponse) {
    RunningIcmRig rig(Opts{{"self_test", "1"}});
    rig.chip.self_test_scale = 0.3;
    const std::string m = [&] {
        try {
            rig.drv->probe();
        } catch (const DeviceError& e) {
            return std::string(e.what());
        }
        return std::string();
    }();
    EXPECT_NE(m.find("self-test failed"), std::string::npos) << m;
    EXPECT_NE(m.find("gyro x response 0.30"), std::string::npos) << m;
    EXPECT_NE(m.find("accel z"), std::string::npos) << m;
}

TEST(Icm42688, SelfTestVerdict) {
    namespace ic = chips::icm426xx;
    const std::array<std::uint8_t, 3> codes = {100, 100, 100};
    const double g = ic::self_test_otp_lsb(3, 100);  // the factory response at code 100
    const ic::StMeans off = {0, 0, 16384, 10, -10, 5};
    ic::StMeans on = {g, g, 16384 + g, 10 + g, -10 - g, 5 + g};
    EXPECT_EQ(ic::self_test_verdict(off, on, codes, codes), "");
    on[4] = -10 - 1.6 * g;  // gyro y too strong
    EXPECT_NE(ic::self_test_verdict(off, on, codes, codes).find("gyro y response 1.60"),
              std::string::npos);
    on[4] = -10 - g;
    ic::StMeans moving = off;
    moving[5] = 21 * 131.0;  // gyro z mean 21 dps: the board moved
    ic::StMeans moved_on = on;
    moved_on[5] = moving[5] + g;
    EXPECT_NE(ic::self_test_verdict(moving, moved_on, codes, codes).find("gyro z offset"),
              std::string::npos);
    // Code 0: the absolute limits (accel 50..1200 mg at 16.384 LSB/mg).
    const std::array<std::uint8_t, 3> none = {0, 0, 0};
    ic::StMeans abs_on = {off[0] + 40 * 16.384, off[1] + 600 * 16.384, off[2] + 1300 * 16.384,
                          off[3] + 61 * 131.0,  off[4] + 61 * 131.0,   off[5] + 61 * 131.0};
    const std::string v = ic::self_test_verdict(off, abs_on, none, none);
    EXPECT_NE(v.find("accel x"), std::string::npos) << v;
    EXPECT_EQ(v.find("accel y"), std::string::npos) << v;
    EXPECT_NE(v.find("accel z"), std::string::npos) << v;
    EXPECT_EQ(v.find("gyro"), std::string::npos) << v;
}

// --- the model ---

TEST(Icm42688Model, SelfTestResponseFromTheFactoryCodes) {
    Icm42688Model m;
    m.write(0x4f, (3 << 5) | 6);  // ±250 dps, 1 kHz
    m.write(0x50, (3 << 5) | 6);  // ±2 g
    m.write(0x4e, 0x0f);
    m.write(0x70, 0x01 | 0x08);  // EN_GX, EN_AX without ACCEL_ST_POWER
    m.advance(0.001, {}, {}, 25);
    const int gx = static_cast<std::int16_t>((m.peek(0, 0x25) << 8) | m.peek(0, 0x26));
    const int ax = static_cast<std::int16_t>((m.peek(0, 0x1f) << 8) | m.peek(0, 0x20));
    EXPECT_EQ(gx, static_cast<int>(std::lround(2620 * std::pow(1.01, 0x98 - 1))));
    EXPECT_EQ(ax, 0);  // the accelerometer's needs ACCEL_ST_POWER
    m.write(0x70, 0x08 | 0x40);
    m.advance(0.001, {}, {}, 25);
    const int ax2 = static_cast<std::int16_t>((m.peek(0, 0x1f) << 8) | m.peek(0, 0x20));
    EXPECT_EQ(ax2, static_cast<int>(std::lround(2620 * std::pow(1.01, 0x8e - 1))));
}

TEST(Icm42688Model, ResetValuesAndBanks) {
    Icm42688Model m;
    EXPECT_EQ(m.read(0x75), 0x47);
    EXPECT_EQ(m.read(0x4c), 0x30);
    EXPECT_EQ(m.read(0x4d), 0x91);
    EXPECT_EQ(m.read(0x4f), 0x06);
    EXPECT_EQ(m.read(0x50), 0x06);
    EXPECT_EQ(m.read(0x52), 0x11);
    EXPECT_EQ(m.read(0x54), 0x23);
    EXPECT_EQ(m.read(0x65), 0x10);
    EXPECT_EQ(m.read(0x1f), 0x80);  // -32768 before any sample
    EXPECT_EQ(m.read(0x2d), 0x10);  // RESET_DONE, cleared on read
    EXPECT_EQ(m.read(0x2d), 0x00);
    m.write(0x76, 1);
    EXPECT_EQ(m.read(0x0b), 0xa0);
    EXPECT_EQ(m.read(0x7a), 0x83);
    EXPECT_EQ(m.read(0x5f), 0x98);  // XG_ST_DATA: factory code, read-only
    m.write(0x5f, 0x00);
    EXPECT_EQ(m.read(0x5f), 0x98);
    m.write(0x76, 2);
    EXPECT_EQ(m.read(0x03), 0x30);
    EXPECT_EQ(m.read(0x76), 2);
    m.write(0x76, 0);
    m.write(0x11, 0x01);  // soft reset
    EXPECT_EQ(m.read(0x2d), 0x10);
}

TEST(Icm42688Model, PacketLayoutHeaderTimestampAndCount) {
    Icm42688Model m;
    m.write(0x5f, 0x07);
    m.write(0x16, 0x40);
    m.write(0x4f, 0x28);  // 100 Hz, ±1000 dps (an ODR change)
    m.write(0x50, 0x48);
    m.write(0x4e, 0x0f);
    m.advance(0.02, {0, 0, 1.0}, {0, 0, 9.80665}, 27.0);
    EXPECT_EQ(m.read(0x2e), 0x00);
    EXPECT_EQ(m.read(0x2f), 32);
    std::uint8_t p[32];
    for (auto& b : p) b = m.read(0x30);
    EXPECT_EQ(p[0], 0x6b);                // accel | gyro | ODR timestamp | both ODRs changed
    EXPECT_EQ(p[16], 0x68);               // no ODR change any more
    EXPECT_EQ((p[5] << 8) | p[6], 8192);  // accel Z at ±4 g: 1 g
    const int gz = static_cast<std::int16_t>((p[11] << 8) | p[12]);
    EXPECT_EQ(gz, static_cast<int>(std::lround(1.0 / kDeg * 32.8)));
    EXPECT_EQ(static_cast<std::int8_t>(p[13]), 4);  // (27 - 25) · 2.07
    const int t1 = (p[14] << 8) | p[15], t2 = (p[30] << 8) | p[31];
    EXPECT_EQ(t1, 10000);  // first sample after 10 ms, 1 µs ticks
    EXPECT_EQ(t2 - t1, 10000);
    EXPECT_EQ(m.read(0x30), 0xff);      // empty
    m.write(0x54, 0x23 | 0x08 | 0x04);  // 16 µs, delta
    m.advance(0.02, {}, {}, 25);
    for (int i = 0; i < 14; ++i) m.read(0x30);
    EXPECT_EQ((m.read(0x30) << 8) | m.read(0x30), 625);  // 10 ms / 16 µs
}

TEST(Icm42688Model, CountLatchEndianAndRecords) {
    Icm42688Model m;
    m.write(0x5f, 0x03);
    m.write(0x16, 0x40);
    m.write(0x4f, 0x06);  // 1 kHz
    m.write(0x4e, 0x0f);
    m.advance(0.020, {}, {}, 25);  // 20 packets: 320 bytes = 0x0140
    EXPECT_EQ(m.read(0x2e), 0x01);
    m.advance(0.001, {}, {}, 25);   // a packet arrives between the two count reads
    EXPECT_EQ(m.read(0x2f), 0x40);  // still the latched value
    m.write(0x4c, 0x10);            // count little-endian
    EXPECT_EQ(m.read(0x2e), 0x50);  // 336 = 0x150, low byte first
    EXPECT_EQ(m.read(0x2f), 0x01);
    m.write(0x4c, 0x30 | 0x40);  // in records
    EXPECT_EQ(m.read(0x2e), 0x00);
    EXPECT_EQ(m.read(0x2f), 21);
}

TEST(Icm42688Model, StreamKeepsNewestStopOnFullKeepsOldest) {
    for (int mode : {0x40, 0x80}) {
        Icm42688Model m;
        m.write(0x5f, 0x03);
        m.write(0x16, static_cast<std::uint8_t>(mode));
        m.write(0x4f, 0x06);
        m.write(0x4e, 0x0f);
        m.advance(0.128, {}, {}, 25);           // 128 packets: full
        m.advance(0.022, {0, 0, 0.5}, {}, 25);  // 22 more
        EXPECT_EQ(m.fifo_bytes(), 2048u);
        EXPECT_EQ(m.read(0x2d) & 0x02, 0x02);  // FIFO_FULL
        EXPECT_EQ(m.read(0x6c), 22);           // FIFO_LOST_PKT0
        EXPECT_EQ(m.packets_lost, 22u);
        std::uint8_t p[16];
        for (int i = 0; i < 2048 - 16; ++i) m.read(0x30);
        for (auto& b : p) b = m.read(0x30);  // the newest packet kept
        const int gz = static_cast<std::int16_t>((p[11] << 8) | p[12]);
        EXPECT_EQ(gz != 0, mode == 0x40) << mode;  // only stream mode made room for the new ones
    }
}

}  // namespace
}  // namespace imud
