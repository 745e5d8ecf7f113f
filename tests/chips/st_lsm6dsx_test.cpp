// LSM6DSO / LSM6DSOX / ISM330DHCX core against the register model (tests/chip_models/
// lsm6dsx_model.*).
#include <bit>
#include <numbers>

#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/chips/mag_test_util.hpp"

namespace imud {
namespace {

using models::Lsm6dsxModel;
using models::ModelBus;
using SxOpts = std::map<std::string, std::string>;

struct SxRig {
    explicit SxRig(const char* chip_name = "lsm6dsox", SxOpts opts = {}, std::uint8_t who = 0x6c,
                   bool spi = false, std::size_t max_burst = 4096)
        : chip(who) {
        const auto& e = chips::find_chip(chip_name);
        chips::ChipArgs a;
        auto b = std::make_unique<ModelBus>(chip, spi ? "spidev0.0" : "i2c-1@0x6a",
                                            spi ? e.spi_quirks : e.i2c_quirks, max_burst);
        bus = b.get();
        a.bus = std::move(b);
        a.spi = spi;
        a.options = std::move(opts);
        drv = e.make(std::move(a));
    }
    std::vector<Sample> run(int n, const Vec3d& gyr, const Vec3d& acc, double temp = 30.0) {
        chip.advance(n / drv->odr_hz(), gyr, acc, temp);
        std::vector<Sample> out;
        drv->read(out);
        return out;
    }
    Lsm6dsxModel chip;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::ChipDriver> drv;
};

constexpr double kSxDeg = std::numbers::pi / 180.0;

TEST(StLsm6dsx, TableRows) {
    for (const char* n : {"lsm6dso", "lsm6dsox", "ism330dhcx"}) {
        const auto& e = chips::find_chip(n);
        EXPECT_EQ(e.default_i2c_address, 0x6a) << n;
        EXPECT_EQ(e.spi_quirks.read_flag, 0x80) << n;
        EXPECT_EQ(e.i2c_quirks.burst_flag, 0x00) << n;
    }
}

TEST(StLsm6dsx, ProbeWritesByteForByte) {
    SxRig rig;
    rig.drv->probe();
    std::vector<std::pair<std::uint8_t, std::uint8_t>> w;
    for (const auto& t : rig.bus->transfers)
        if (t.write) w.emplace_back(t.reg, t.data.at(0));
    const std::vector<std::pair<std::uint8_t, std::uint8_t>> want = {
        {0x01, 0x00},  // FUNC_CFG_ACCESS: user page
        {0x12, 0x05},  // SW_RESET
        {0x12, 0x44},  // BDU, IF_INC
        {0x18, 0xe2},  // CTRL9_XL: I3C off
        {0x0d, 0x02},  // INT1: gyro data-ready
        {0x10, 0x48},  // CTRL1_XL: 104 Hz, ±4 g
        {0x11, 0x44},  // CTRL2_G: 104 Hz, ±500 dps
        {0x09, 0x44},  // BDR_GY = BDR_XL = 104 Hz
        {0x0a, 0x00},  // bypass: empty
        {0x0a, 0x26},  // temperature at 12.5 Hz, continuous
    };
    EXPECT_EQ(w, want);
    EXPECT_EQ(rig.drv->model(), "lsm6dsox");
}

TEST(StLsm6dsx, ResetClearsAndUserPageIsSelected) {
    SxRig rig;
    rig.chip.write(0x10, 0xa0);  // an earlier user's accel setting
    rig.chip.write(0x01, 0x80);  // and the embedded-function page left selected
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0x01), 0x00);
    EXPECT_EQ(rig.chip.peek(0x12), 0x44);
    EXPECT_EQ(rig.chip.peek(0x10), 0x48);
}

TEST(StLsm6dsx, Identity) {
    {
        SxRig rig("ism330dhcx", {}, 0x6c);
        rig.drv->probe();
        EXPECT_EQ(rig.drv->model(), "lsm6dso");
        EXPECT_EQ(rig.drv->stats().at("whoami_mismatch"), 1u);
        EXPECT_EQ(rig.drv->take_warnings().size(), 1u);
    }
    {
        SxRig rig("ism330dhcx", SxOpts{{"gyro_range", "4000"}}, 0x6c);
        rig.drv->probe();
        EXPECT_EQ(std::get<std::string>(rig.drv->get_control("gyro_range")), "2000");
        EXPECT_EQ(rig.chip.peek(0x11) & 0x0f, 0x0c);
    }
    {
        SxRig rig("lsm6dso", {}, 0x69);  // an LSM6DS3 or LSM9DS1: not this map
        const std::string m = mag_test::error_of([&] { rig.drv->probe(); });
        EXPECT_NE(m.find("0x69"), std::string::npos) << m;
        EXPECT_NE(m.find("0x6c (lsm6dso"), std::string::npos) << m;
        std::size_t writes = 0;
        for (const auto& t : rig.bus->transfers) writes += t.write;
        EXPECT_EQ(writes, 1u);  // FUNC_CFG_ACCESS only
    }
}

TEST(StLsm6dsx, ControlsToRegisters) {
    SxRig rig("ism330dhcx", SxOpts{{"odr", "833"}, {"accel_range", "16"}, {"gyro_range", "4000"}},
              0x6b);
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0x10), 0x74);  // 833 Hz, FS_XL 01
    EXPECT_EQ(rig.chip.peek(0x11), 0x71);  // 833 Hz, FS_4000
    EXPECT_EQ(rig.chip.peek(0x09), 0x77);
    rig.chip.advance(0.01, {}, {}, 25);
    EXPECT_GT(rig.chip.fifo_words(), 0u);
    rig.drv->set_control("gyro_range", std::string("125"));
    EXPECT_EQ(rig.chip.peek(0x11), 0x72);
    EXPECT_EQ(rig.chip.fifo_words(), 0u);  // re-armed through bypass
    EXPECT_THROW(SxRig("lsm6dsox", SxOpts{{"gyro_range", "4000"}}), DeviceError);
    EXPECT_THROW(SxRig("lsm6dsox", SxOpts{{"odr", "100"}}), DeviceError);
    EXPECT_THROW(SxRig("lsm6dsox", SxOpts{{"fifo", "x"}}), DeviceError);
    EXPECT_THROW(SxRig("lsm6dsox", SxOpts{{"mag", "bogus"}}), DeviceError);
}

TEST(StLsm6dsx, ScalingAtEveryRange) {
    const Vec3d gyr = {0.3, -0.7, 1.1};
    const Vec3d acc = {1.5, -0.4, 9.7};
    for (const char* g : {"125", "250", "500", "1000", "2000", "4000"}) {
        for (const char* a : {"2", "4", "8", "16"}) {
            SxRig rig("ism330dhcx", SxOpts{{"gyro_range", g}, {"accel_range", a}}, 0x6b);
            rig.drv->probe();
            const double gmax = std::stod(g) * kSxDeg * 0.9;
            const Vec3d gi = {std::clamp(gyr[0], -gmax, gmax), std::clamp(gyr[1], -gmax, gmax),
                              std::clamp(gyr[2], -gmax, gmax)};
            const Vec3d ai = {acc[0], acc[1], std::min(acc[2], std::stod(a) * 9.80665 * 0.9)};
            const auto out = rig.run(10, gi, ai);
            ASSERT_EQ(out.size(), 10u) << g << " " << a;
            for (const auto& s : out)
                for (std::size_t i = 0; i < 3; ++i) {
                    EXPECT_NEAR(s.gyr[i], gi[i], rig.chip.gyro_lsb() / 2 + 1e-12) << g;
                    EXPECT_NEAR(s.acc[i], ai[i], rig.chip.accel_lsb() / 2 + 1e-12) << a;
                }
        }
    }
}

TEST(StLsm6dsx, FifoWordsInWholeWordBurstsWithTemperature) {
    SxRig rig("lsm6dsox", {}, 0x6c, false, 32);
    rig.drv->probe();
    rig.bus->transfers.clear();
    const auto out = rig.run(52, {0, 0, 0.2}, {0, 0, 9.8}, 33.3);  // 0.5 s
    EXPECT_EQ(out.size(), 52u);
    int with_temp = 0;
    for (const auto& s : out) with_temp += s.has(kHasTemp);
    EXPECT_GE(with_temp, 6);  // 12.5 Hz for 0.5 s
    EXPECT_LE(with_temp, 7);
    for (const auto& s : out) {
        if (s.has(kHasTemp)) {
            EXPECT_NEAR(s.temp_c, 33.3, 0.5 / 256);
        }
    }
    ASSERT_GE(rig.bus->transfers.size(), 2u);
    EXPECT_EQ(rig.bus->transfers[0].reg, 0x3a);
    for (std::size_t i = 1; i < rig.bus->transfers.size(); ++i) {
        EXPECT_EQ(rig.bus->transfers[i].reg, 0x78);
        EXPECT_EQ(rig.bus->transfers[i].data.size() % 7, 0u);
        EXPECT_LE(rig.bus->transfers[i].data.size(), 28u);
    }
    EXPECT_EQ(rig.chip.fifo_words(), 0u);
}

TEST(StLsm6dsx, HalfPairWaitsForTheNextRead) {
    SxRig rig;
    rig.drv->probe();
    rig.chip.advance(1 / 104.0, {0.1, 0, 0}, {0, 0, 9.8}, 25);
    // One time slot: a gyro and an accel word, one sample.
    std::vector<Sample> out;
    ASSERT_EQ(rig.chip.fifo_words(), 2u);
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 1u);
    // A gyro word alone (accel off) waits across the read; the next slot's gyro word replaces
    // it (counted) and pairs with that slot's accel word.
    rig.chip.write(0x10, 0x00);
    rig.chip.advance(1 / 104.0, {0.2, 0, 0}, {}, 25);
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 1u);
    rig.chip.write(0x10, 0x48);
    rig.chip.advance(1 / 104.0, {0.2, 0, 0}, {0, 0, 9.8}, 25);
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 2u);
    EXPECT_EQ(rig.drv->stats().at("fifo_unpaired"), 1u);
}

TEST(StLsm6dsx, OverrunIsReportedOnceAndWordsStillRead) {
    SxRig rig;
    rig.drv->probe();
    rig.chip.advance(4.0, {}, {0, 0, 9.8}, 25);  // 832 gyro+accel words + 50 temperature > 512
    std::vector<Sample> out;
    const auto r = rig.drv->read(out);
    EXPECT_TRUE(r.fifo_overflow);
    EXPECT_GE(out.size(), 240u);
    EXPECT_EQ(rig.drv->stats().at("fifo_overflows"), 1u);
    out.clear();
    EXPECT_FALSE(rig.drv->read(out).fifo_overflow);
}

TEST(StLsm6dsx, DataRegistersWithoutFifo) {
    SxRig rig("lsm6dso", SxOpts{{"fifo", "0"}});
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0x0a), 0x00);
    std::vector<Sample> out;
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 0u);
    rig.bus->transfers.clear();
    rig.chip.advance(1 / 104.0, {0.5, 0, -0.5}, {0, 9.8, 0}, 41.0);
    rig.drv->read(out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].gyr[2], -0.5, rig.chip.gyro_lsb() / 2);
    EXPECT_NEAR(out[0].acc[1], 9.8, rig.chip.accel_lsb() / 2);
    EXPECT_NEAR(out[0].temp_c, 41.0, 0.5 / 256);
    ASSERT_EQ(rig.bus->transfers.size(), 2u);
    EXPECT_EQ(rig.bus->transfers[1].reg, 0x20);
    EXPECT_EQ(rig.bus->transfers[1].data.size(), 14u);
    rig.drv->read(out);
    EXPECT_EQ(out.size(), 1u);  // GDA cleared
    EXPECT_EQ(rig.drv->stats().at("not_ready"), 2u);
}

TEST(StLsm6dsx, SpiDisablesI2c) {
    SxRig rig("lsm6dsox", {}, 0x6c, true);
    rig.drv->probe();
    EXPECT_EQ(rig.chip.peek(0x13), 0x04);
    EXPECT_EQ(rig.bus->transfers[1].reg, 0x8f);  // WHO_AM_I with the read flag
}

// --- the model ---

TEST(StLsm6dsxModel, ResetValuesPagesAndAutoIncrement) {
    Lsm6dsxModel m;
    EXPECT_EQ(m.read(0x0f), 0x6c);
    EXPECT_EQ(m.read(0x02), 0x3f);
    EXPECT_EQ(m.read(0x12), 0x04);
    EXPECT_EQ(m.read(0x18), 0xe0);
    EXPECT_EQ(m.next_register(0x10), 0x11);
    EXPECT_EQ(m.next_register(0x7e), 0x78);
    m.write(0x12, 0x00);  // IF_INC off
    EXPECT_EQ(m.next_register(0x10), 0x10);
    m.write(0x01, 0x80);
    EXPECT_NE(m.read(0x0f), 0x6c);  // the embedded-function page has no WHO_AM_I
    m.write(0x01, 0x00);
    m.write(0x12, 0x01);
    EXPECT_EQ(m.read(0x12), 0x04);
    m.write(0x11, 0x01);  // FS_4000 does not exist on the LSM6DSOX
    EXPECT_EQ(m.read(0x11), 0x00);
}

TEST(StLsm6dsxModel, TagsCountParityAndStatus) {
    Lsm6dsxModel m;
    m.write(0x10, 0x40);  // 104 Hz
    m.write(0x11, 0x40);
    m.write(0x09, 0x44);
    m.write(0x07, 3);     // watermark 3 words
    m.write(0x0a, 0x01);  // FIFO mode
    m.advance(2 / 104.0, {}, {}, 25);
    EXPECT_EQ(m.read(0x3a), 4);
    EXPECT_EQ(m.read(0x3b) & 0x80, 0x80);  // WTM_IA
    std::array<std::uint8_t, 4> tags{};
    for (auto& t : tags) {
        t = m.read(0x78);
        for (std::uint8_t r = 0x79; r <= 0x7e; ++r) m.read(r);
    }
    EXPECT_EQ(tags[0] >> 3, 0x01);
    EXPECT_EQ(tags[1] >> 3, 0x02);
    EXPECT_EQ((tags[0] >> 1) & 3, (tags[1] >> 1) & 3);        // one time slot
    EXPECT_EQ((tags[2] >> 1) & 3, ((tags[0] >> 1) + 1) & 3);  // the next
    for (auto t : tags) EXPECT_EQ(std::popcount(t) % 2, 0) << int(t);
    EXPECT_EQ(m.read(0x3a), 0);
    m.advance(300 / 104.0, {}, {}, 25);  // 600 words: FIFO mode stops at 512
    EXPECT_EQ(m.fifo_words(), 512u);
    EXPECT_EQ(m.read(0x3b) & 0x23, 0x22);  // FULL_IA, DIFF_FIFO[9:8] = 10
    EXPECT_EQ(m.read(0x3b) & 0x48, 0x00);  // no overrun in FIFO mode
}

}  // namespace
}  // namespace imud
