// LSM6DSO-family sensor hub (devices/chips/st/lsm6dsx_shub.*) against the register model's hub
// (tests/chip_models/lsm6dsx_model_shub.cpp) with a LIS2MDL / LIS3MDL model on its aux bus.
#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/st/lsm6dsx.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/chip_models/st_mag_models.hpp"
#include "tests/chips/mag_test_util.hpp"

namespace imud {
namespace {

using models::Lsm6dsxModel;
using models::ModelBus;
using ShOpts = std::map<std::string, std::string>;
using ShWrites = std::vector<std::pair<std::uint8_t, std::uint8_t>>;

/// Passes everything to `inner` and records the writes that reach the magnetometer.
class ShRecordingMag final : public models::AuxChipModel {
public:
    explicit ShRecordingMag(models::AuxChipModel& inner) : inner_(inner) {}
    std::uint8_t read(std::uint8_t reg) override { return inner_.read(reg); }
    void write(std::uint8_t reg, std::uint8_t v) override {
        writes.emplace_back(reg, v);
        inner_.write(reg, v);
    }
    std::uint8_t next_register(std::uint8_t reg) const override {
        return inner_.next_register(reg);
    }
    void advance(double dt, const Vec3d& f) override { inner_.advance(dt, f); }
    ShWrites writes;

private:
    models::AuxChipModel& inner_;
};

struct ShRig {
    explicit ShRig(ShOpts opts, models::AuxChipModel* mag, std::uint8_t mag_addr = 0x1e,
                   bool spi = false)
        : rec(mag ? std::make_unique<ShRecordingMag>(*mag) : nullptr) {
        if (rec) chip.attach_aux(mag_addr, rec.get());
        const auto& e = chips::find_chip("lsm6dsox");
        auto b = std::make_unique<ModelBus>(chip, spi ? "spidev0.0" : "i2c-1@0x6a",
                                            spi ? e.spi_quirks : e.i2c_quirks, 28);
        bus = b.get();
        chips::ChipArgs a;
        a.bus = std::move(b);
        a.spi = spi;
        a.options = std::move(opts);
        a.options.emplace("mag_bus", "shub");
        // The hub's waits run the chip (and so the magnetometer) for as long.
        drv = chips::make_lsm6dsx(std::move(a), "lsm6dsox", [this](std::chrono::microseconds d) {
            const double dt = std::chrono::duration<double>(d).count();
            slept_s += dt;
            chip.advance(dt, {}, {0, 0, 9.8}, 25);
        });
    }
    std::vector<Sample> run(int n) {
        chip.advance(n / drv->odr_hz(), {0.1, 0, 0}, {0, 0, 9.8}, 25);
        std::vector<Sample> out;
        drv->read(out);
        return out;
    }
    Lsm6dsxModel chip;
    std::unique_ptr<ShRecordingMag> rec;
    ModelBus* bus = nullptr;
    std::unique_ptr<chips::ChipDriver> drv;
    double slept_s = 0;
};

TEST(StLsm6dsxShub, ConfiguresTheLis2mdlAsItsOwnDriverDoes) {
    models::Lis2mdlModel mag;
    ShRig rig({{"mag", "lis2mdl"}}, &mag);
    rig.drv->probe();
    EXPECT_TRUE(rig.drv->has_mag());
    // lis2mdl.cpp's probe, byte for byte, through DATAWRITE_SLV0.
    const ShWrites want = {{0x60, 0x20}, {0x62, 0x10}, {0x61, 0x02}, {0x60, 0x8c}};
    EXPECT_EQ(rig.rec->writes, want);
    EXPECT_EQ(mag.peek(0x60), 0x8c);
    // Then SLV0 reads OUTX_L_REG.. 6 bytes, batched, SHUB_ODR 104 Hz (the LIS2MDL's 100 Hz).
    EXPECT_EQ(rig.chip.peek_shub(0x15), 0x3d);
    EXPECT_EQ(rig.chip.peek_shub(0x16), 0x68);
    EXPECT_EQ(rig.chip.peek_shub(0x17), 0x0e);
    EXPECT_EQ(rig.chip.peek_shub(0x14), 0x04);  // MASTER_ON, no pull-ups
    EXPECT_EQ(rig.chip.peek(0x01), 0x00);       // the user page again
    EXPECT_EQ(rig.chip.fifo_words(), 0u);       // the probe's words were dropped
    EXPECT_LT(rig.slept_s, 1.0);                // 6 one-shots of ~3 periods at 104 Hz
}

TEST(StLsm6dsxShub, FifoSamplesCarryTheFieldWithinHalfAnLsb) {
    models::Lis2mdlModel mag;
    ShRig rig({{"mag", "lis2mdl"}}, &mag);
    rig.drv->probe();
    rig.chip.aux_field_ut = {21.3, -4.7, 40.2};
    rig.run(2);  // the first hub cycles may read the field of before
    const auto out = rig.run(104);
    ASSERT_EQ(out.size(), 104u);
    std::size_t with_mag = 0;
    for (const auto& s : out) {
        if (!s.has(kHasMag)) continue;
        ++with_mag;
        for (std::size_t i = 0; i < 3; ++i)
            EXPECT_NEAR(s.mag[i], rig.chip.aux_field_ut[i], 0.15 / 2 + 1e-9) << i;
        EXPECT_NEAR(s.gyr[0], 0.1, rig.chip.gyro_lsb() / 2);
    }
    EXPECT_GE(with_mag, 100u);  // one hub word per slot, on the next sample
    EXPECT_GE(rig.drv->stats().at("mag_readings"), 100u);
    EXPECT_EQ(rig.drv->stats().at("fifo_other_tags"), 0u);
}

TEST(StLsm6dsxShub, RegisterModePollsSensorHubOutputsOfALis3mdlAt0x1c) {
    models::Lis3mdlModel mag;
    ShRig rig({{"mag", "lis3mdl_1c"}, {"fifo", "0"}, {"shub_pullup", "1"}}, &mag, 0x1c);
    rig.drv->probe();
    EXPECT_EQ(mag.peek(0x20), 0x7c);  // lis3mdl.cpp's setting, through the hub
    EXPECT_EQ(mag.peek(0x22), 0x00);  // continuous
    EXPECT_EQ(rig.chip.peek_shub(0x15), 0x39);
    EXPECT_EQ(rig.chip.peek_shub(0x16), 0xa8);  // OUT_X_L with the auto-increment MSB
    EXPECT_EQ(rig.chip.peek_shub(0x17), 0x06);  // 104 Hz, not batched, 6 bytes
    EXPECT_EQ(rig.chip.peek_shub(0x14), 0x0c);  // MASTER_ON, SHUB_PU_EN
    rig.chip.aux_field_ut = {-12.5, 33.1, 7.9};
    const double half = 100.0 / 6842 / 2 + 1e-9;
    std::size_t with_mag = 0;
    for (int i = 0; i < 20; ++i) {
        for (const auto& s : rig.run(1)) {
            if (!s.has(kHasMag)) continue;
            ++with_mag;
            for (std::size_t k = 0; k < 3; ++k)
                EXPECT_NEAR(s.mag[k], rig.chip.aux_field_ut[k], half) << k;
        }
    }
    EXPECT_GE(with_mag, 18u);
    EXPECT_EQ(rig.chip.peek(0x01), 0x00);
}

TEST(StLsm6dsxShub, NoMagnetometerOnTheAuxBusIsAClearProbeError) {
    ShRig rig({{"mag", "lis2mdl"}}, nullptr);
    const std::string m = mag_test::error_of([&] { rig.drv->probe(); });
    EXPECT_NE(m.find("not found on the sensor hub"), std::string::npos) << m;
    EXPECT_NE(m.find("0x1e"), std::string::npos) << m;
    EXPECT_NE(m.find("NACK"), std::string::npos) << m;
    EXPECT_EQ(rig.chip.peek_shub(0x14) & 0x04, 0);  // master left off
    EXPECT_EQ(rig.chip.peek(0x01), 0x00);
}

TEST(StLsm6dsxShub, AMagnetometerThatStopsAnsweringIsCountedNotFatal) {
    models::Lis2mdlModel mag;
    {
        ShRig rig({{"mag", "lis2mdl"}, {"fifo", "0"}}, &mag);
        rig.drv->probe();
        rig.chip.attach_aux(0x1e, nullptr);
        std::size_t samples = 0;
        for (int i = 0; i < 5; ++i)
            for (const auto& s : rig.run(1)) {
                ++samples;
                EXPECT_FALSE(s.has(kHasMag));
            }
        EXPECT_EQ(samples, 5u);
        EXPECT_EQ(rig.drv->stats().at("mag_errors"), 5u);
    }
    {
        ShRig rig({{"mag", "lis2mdl"}}, &mag);
        rig.drv->probe();
        rig.chip.attach_aux(0x1e, nullptr);
        EXPECT_EQ(rig.run(10).size(), 10u);
        EXPECT_EQ(rig.drv->stats().at("mag_errors"), 10u);  // one NACK word per hub cycle
    }
}

TEST(StLsm6dsxShub, WorksWhenTheHostBusIsSpi) {
    models::Lis2mdlModel mag;
    ShRig rig({{"mag", "lis2mdl"}}, &mag, 0x1e, true);
    rig.drv->probe();
    rig.chip.aux_field_ut = {1, 2, 3};
    rig.run(2);
    const auto out = rig.run(10);
    ASSERT_FALSE(out.empty());
    ASSERT_TRUE(out.back().has(kHasMag));
    EXPECT_NEAR(out.back().mag[2], 3, 0.075 + 1e-9);
}

TEST(StLsm6dsxShub, BadCombinationsAreClearErrors) {
    auto err = [](ShOpts o) {
        chips::ChipArgs a;
        Lsm6dsxModel chip;
        a.bus = std::make_unique<ModelBus>(chip, "i2c-1@0x6a");
        a.options = std::move(o);
        return mag_test::error_of([&] { chips::find_chip("lsm6dso").make(std::move(a)); });
    };
    EXPECT_NE(err({{"mag_bus", "shub"}}).find("not mag=none"), std::string::npos);
    EXPECT_NE(err({{"mag_bus", "shub"}, {"mag", "mmc5983ma"}}).find("lis2mdl, lis3mdl"),
              std::string::npos);
    EXPECT_NE(err({{"mag_bus", "aux"}, {"mag", "lis2mdl"}}).find("expected host or shub"),
              std::string::npos);
    EXPECT_NE(err({{"mag", "lis2mdl"}, {"shub_pullup", "1"}}).find("only with mag_bus=shub"),
              std::string::npos);
    EXPECT_NE(err({{"mag", "lis2mdl"}, {"mag_bus", "shub"}, {"shub_pullup", "2"}})
                  .find("expected 0 or 1"),
              std::string::npos);
    EXPECT_EQ(err({{"mag", "lis2mdl"}, {"mag_bus", "host"}}), "");
    EXPECT_EQ(err({{"mag", "lis3mdl"}, {"mag_bus", "shub"}}), "");
}

// --- the model's hub ---

TEST(StLsm6dsxShubModel, CycleReadsWritesNackAndWriteOnce) {
    Lsm6dsxModel m;
    models::Lis2mdlModel mag;
    m.attach_aux(0x1e, &mag);
    m.write(0x10, 0x40);  // accelerometer 104 Hz: the trigger
    m.write(0x01, 0x40);  // sensor-hub page
    m.write(0x15, 0x1e << 1 | 1);
    m.write(0x16, 0x4f);  // WHO_AM_I
    m.write(0x17, 0x01);
    EXPECT_EQ(m.read(0x02), 0x00);
    m.write(0x14, 0x04);  // MASTER_ON
    m.advance(1 / 104.0, {}, {}, 25);
    EXPECT_EQ(m.read(0x02), 0x40);
    EXPECT_EQ(m.read(0x22), 0x01);  // ENDOP
    EXPECT_EQ(m.peek(0x39), 0x01);  // mirrored in the user page
    // Nothing at 0x1c: SLAVE0_NACK.
    m.write(0x15, 0x1c << 1 | 1);
    m.advance(1 / 104.0, {}, {}, 25);
    EXPECT_EQ(m.read(0x22), 0x09);
    // A write once: one write, WR_ONCE_DONE, however many cycles.
    m.write(0x15, 0x1e << 1);
    m.write(0x16, 0x45);  // OFFSET_X_REG_L
    m.write(0x21, 0x07);
    m.write(0x14, 0x44);
    m.advance(3 / 104.0, {}, {}, 25);
    EXPECT_EQ(mag.peek(0x45), 0x07);
    EXPECT_EQ(m.read(0x22), 0x81);
    mag.write(0x45, 0x00);
    m.advance(2 / 104.0, {}, {}, 25);
    EXPECT_EQ(mag.peek(0x45), 0x00);
    // The accelerometer off: no cycles.
    const auto cycles = m.shub_cycles;
    m.write(0x01, 0x00);
    m.write(0x10, 0x00);
    m.write(0x11, 0x40);
    m.advance(5 / 104.0, {}, {}, 25);
    EXPECT_EQ(m.shub_cycles, cycles);
    // RST_MASTER_REGS clears the master registers.
    m.write(0x01, 0x40);
    m.write(0x14, 0x80);
    EXPECT_EQ(m.read(0x14), 0x00);
    EXPECT_EQ(m.read(0x15), 0x00);
}

TEST(StLsm6dsxShubModel, BatchedWordsFollowTheAccelerometerAtShubOdr) {
    Lsm6dsxModel m;
    models::Lis2mdlModel mag;
    mag.write(0x60, 0x0c);  // continuous 100 Hz
    m.attach_aux(0x1e, &mag);
    m.aux_field_ut = {15, 0, -30};
    m.write(0x10, 0x50);  // accelerometer 208 Hz
    m.write(0x09, 0x05);  // BDR_XL 208 Hz
    m.write(0x0a, 0x06);  // continuous
    m.write(0x01, 0x40);
    m.write(0x15, 0x1e << 1 | 1);
    m.write(0x16, 0x68);
    m.write(0x17, 0x40 | 0x08 | 6);  // SHUB_ODR 52 Hz, batched
    m.write(0x14, 0x04);
    m.write(0x01, 0x00);
    m.advance(1.0, {}, {}, 25);
    int accel = 0, hub = 0;
    int last_tag = 0;
    while (m.fifo_words() > 0) {
        const int tag = m.read(0x78) >> 3;
        std::array<std::uint8_t, 6> d{};
        for (std::size_t i = 0; i < 6; ++i) d[i] = m.read(static_cast<std::uint8_t>(0x79 + i));
        accel += tag == 0x02;
        if (tag == 0x0e) {
            ++hub;
            EXPECT_EQ(last_tag, 0x02);  // after the slot's accelerometer word
            EXPECT_EQ(static_cast<std::int16_t>(d[0] | d[1] << 8), 100);   // 15 µT / 0.15
            EXPECT_EQ(static_cast<std::int16_t>(d[4] | d[5] << 8), -200);  // -30 µT
        }
        last_tag = tag;
    }
    EXPECT_EQ(accel, 208);
    EXPECT_EQ(hub, 52);
}

}  // namespace
}  // namespace imud
