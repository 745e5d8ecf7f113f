// The kernel tier's i2c-icm42688 and i2c-lsm6dsox cases in one process, without the kernel:
// the chip core talks to a passive register file (what i2c-stub is), and a mirror that does
// what kt-imu-i2c does (copy the driver's writes into the model, resets first; copy what the
// model shows back, the registers just taken from the driver last) runs between the driver's
// transfers, as the player runs beside it. Then, sample by sample, the model steps, the mirror
// copies, the driver reads once (one data-ready edge), and the values must be the played ones
// within half an LSB.
#include <algorithm>
#include <array>
#include <functional>

#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/icm42688.hpp"
#include "tests/chip_models/icm42688_model.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"

namespace imud {
namespace {

using models::ModelBus;

/// i2c-stub: reads have no side effects, writes stay.
class PassiveFile final : public models::RegisterModel {
public:
    std::uint8_t read(std::uint8_t reg) override { return r[reg]; }
    void write(std::uint8_t reg, std::uint8_t v) override { r[reg] = v; }
    std::array<std::uint8_t, 256> r{};
};

/// StubMirror's rules over a PassiveFile.
class Mirror {
public:
    Mirror(PassiveFile& stub, models::RegisterModel& model,
           std::function<std::uint8_t(std::uint8_t)> peek, std::uint8_t reset_reg)
        : stub_(stub), model_(model), peek_(std::move(peek)), reset_(reset_reg) {
        for (int i = 0; i < 0x80; ++i) shadow_[i] = stub_.r[i];
    }
    void pull() {
        pulled_.clear();
        auto take = [&](std::uint8_t r) {
            if (stub_.r[r] == shadow_[r]) return;
            shadow_[r] = stub_.r[r];
            model_.write(r, stub_.r[r]);
            pulled_.push_back(r);
        };
        take(reset_);
        for (int r = 0; r < 0x80; ++r) take(static_cast<std::uint8_t>(r));
    }
    void push() {
        std::vector<std::uint8_t> last;
        for (int i = 0; i < 0x80; ++i) {
            const auto r = static_cast<std::uint8_t>(i);
            if (peek_(r) == shadow_[r]) continue;
            if (std::find(pulled_.begin(), pulled_.end(), r) != pulled_.end()) {
                last.push_back(r);
                continue;
            }
            stub_.r[r] = shadow_[r] = peek_(r);
        }
        for (auto r : last) stub_.r[r] = shadow_[r] = peek_(r);
        pulled_.clear();
    }

private:
    PassiveFile& stub_;
    models::RegisterModel& model_;
    std::function<std::uint8_t(std::uint8_t)> peek_;
    std::uint8_t reset_;
    std::array<std::uint8_t, 256> shadow_{};
    std::vector<std::uint8_t> pulled_;
};

/// The stub as the driver's bus; every `every`-th transfer the mirror runs first (the player
/// beside the driver).
class StubBus final : public bus::RegisterBus {
public:
    StubBus(PassiveFile& f, Mirror& m, int every)
        : inner_(f, "i2c-9@stub", {}, 32), m_(m), every_(every) {}
    std::string name() const override { return inner_.name(); }
    std::size_t max_burst() const override { return inner_.max_burst(); }
    void read(std::uint8_t reg, std::span<std::uint8_t> out) override {
        tick();
        inner_.read(reg, out);
    }
    void write(std::uint8_t reg, std::span<const std::uint8_t> d) override {
        tick();
        inner_.write(reg, d);
    }

private:
    void tick() {
        if (++n_ % every_ == 0) {
            m_.pull();
            m_.push();
        }
    }
    ModelBus inner_;
    Mirror& m_;
    int every_;
    int n_ = 0;
};

struct Played {
    Vec3d gyr, acc;
    double temp;
};
Played trajectory_at(int k) {
    Played p{};
    for (std::size_t i = 0; i < 3; ++i) {
        p.gyr[i] = 1.5 * std::sin(0.9 * k + 2.1 * static_cast<double>(i));
        p.acc[i] = 0.6 * 9.80665 * std::cos(0.7 * k + 2.1 * static_cast<double>(i));
    }
    p.temp = 25.0 + 2.0 * std::sin(0.05 * k);
    return p;
}

template <class Advance, class Consumed>
void play(Mirror& mirror, chips::ChipDriver& drv, Advance advance, Consumed consumed, double glsb,
          double alsb, double tlsb) {
    for (int k = 0; k < 40; ++k) {
        const Played p = trajectory_at(k);
        mirror.pull();
        if (k > 0) consumed();
        advance(p);
        mirror.push();
        std::vector<Sample> out;
        drv.read(out);
        ASSERT_EQ(out.size(), 1u) << "sample " << k;
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR(out[0].gyr[i], p.gyr[i], 0.51 * glsb) << k;
            EXPECT_NEAR(out[0].acc[i], p.acc[i], 0.51 * alsb) << k;
        }
        EXPECT_NEAR(out[0].temp_c, p.temp, 0.51 * tlsb) << k;
    }
}

// The mirror copies after every `every` driver transfers: 1 sees each write alone, larger
// intervals see several at once (a reset with its configuration, a bank switch with the
// registers around it), as the player's 5 ms copies do.
constexpr int kMirrorIntervals[] = {1, 2, 3, 4, 5, 7, 11, 13};

void icm42688_on_stub(int every) {
    models::Icm42688Model model;
    PassiveFile stub;
    // The player's first copy: the power-on registers; the mirror starts from there.
    for (int r = 0; r < 0x80; ++r) stub.r[r] = model.peek(0, static_cast<std::uint8_t>(r));
    models::Icm42688Bank0View view(model);  // what kt-imu-i2c mirrors through
    Mirror mirror(
        stub, view, [&](std::uint8_t r) { return model.peek(0, r); }, 0x11);
    chips::ChipArgs a;
    a.bus = std::make_unique<StubBus>(stub, mirror, every);
    a.options = {{"fifo", "0"}, {"odr", "100"}};
    chips::inv::InvTiming t;
    t.sleep = [](std::chrono::microseconds) {};
    auto drv = chips::make_icm426xx(std::move(a), chips::kIcm42688WhoAmI, t);
    drv->probe();
    mirror.pull();
    mirror.push();
    ASSERT_DOUBLE_EQ(model.odr_hz(), 100) << "every " << every;
    EXPECT_EQ(model.peek(0, 0x4e), 0x0f);
    play(
        mirror, *drv, [&](const Played& p) { model.advance(0.01, p.gyr, p.acc, p.temp); },
        [&] { view.read(0x2d); }, model.gyro_lsb(), model.accel_lsb(), 1 / 132.48);
}

void lsm6dsox_on_stub(int every) {
    models::Lsm6dsxModel model(0x6c);
    PassiveFile stub;
    for (int r = 0; r < 0x80; ++r) stub.r[r] = model.peek(static_cast<std::uint8_t>(r));
    Mirror mirror(
        stub, model, [&](std::uint8_t r) { return model.peek(r); }, 0x12);
    chips::ChipArgs a;
    a.bus = std::make_unique<StubBus>(stub, mirror, every);
    a.options = {{"fifo", "0"}, {"odr", "104"}};
    auto drv = chips::find_chip("lsm6dsox").make(std::move(a));
    drv->probe();
    mirror.pull();
    mirror.push();
    EXPECT_EQ(model.peek(0x12), 0x44) << "every " << every;
    EXPECT_EQ(model.peek(0x11) >> 4, 4);
    play(
        mirror, *drv, [&](const Played& p) { model.advance(1 / 104.0, p.gyr, p.acc, p.temp); },
        [&] {
            for (std::uint8_t r = 0x20; r < 0x2e; ++r) model.read(r);
        },
        model.gyro_lsb(), model.accel_lsb(), 1 / 256.0);
}

TEST(PassiveStub, Icm42688AsInTheKernelCase) {
    for (int every : kMirrorIntervals) {
        SCOPED_TRACE(every);
        icm42688_on_stub(every);
    }
}

TEST(PassiveStub, Lsm6dsoxAsInTheKernelCase) {
    for (int every : kMirrorIntervals) {
        SCOPED_TRACE(every);
        lsm6dsox_on_stub(every);
    }
}

// Without the bank-0 view, a copy that takes a REG_BANK_SEL write together with others hands
// the model bank-0 registers while it is in bank 1 or 2: why the player mirrors through it.
TEST(PassiveStub, BankSwitchesOutOfOrderWithoutTheView) {
    models::Icm42688Model model;
    PassiveFile stub;
    for (int r = 0; r < 0x80; ++r) stub.r[r] = model.peek(0, static_cast<std::uint8_t>(r));
    Mirror mirror(
        stub, model, [&](std::uint8_t r) { return model.peek(0, r); }, 0x11);
    chips::ChipArgs a;
    a.bus = std::make_unique<StubBus>(stub, mirror, 7);
    a.options = {{"fifo", "0"}};
    chips::inv::InvTiming t;
    t.sleep = [](std::chrono::microseconds) {};
    auto drv = chips::make_icm426xx(std::move(a), chips::kIcm42688WhoAmI, t);
    drv->probe();
    mirror.pull();
    EXPECT_NE(model.peek(0, 0x4e), 0x0f);  // PWR_MGMT0 went to another bank
}

}  // namespace
}  // namespace imud
