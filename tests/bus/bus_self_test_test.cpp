// ?SELFTEST's path through the i2c: backend: BusDevice::self_test hands the MPU-9250 core's
// self-test to the reader thread, which runs it between two reads on the register model (run
// in real time by the bus wrapper below), reports through the callback and streams on.
#include <algorithm>
#include <chrono>
#include <future>
#include <mutex>

#include <gtest/gtest.h>

#include "devices/busdev/bus_device.hpp"
#include "devices/mono_clock.hpp"
#include "devices/units.hpp"
#include "tests/chip_models/invensense_mpu_model.hpp"

namespace imud {
namespace {

using namespace std::chrono_literals;

const Vec3d kStGyr{0.01, 0, -0.01}, kStAcc{0, 0, kStandardGravity};

/// A RegisterBus that lets the model's time pass with the clock's before every transfer, so
/// the chip core's own waits (real sleeps) see samples come as on a real chip.
class RealTimeBus final : public bus::RegisterBus {
public:
    RealTimeBus(models::InvMpuModel& m, std::mutex& mu, std::int64_t& last_ns)
        : model_(m), bus_(m, "/dev/i2c-1@0x68"), mu_(mu), last_ns_(last_ns) {}
    std::string name() const override { return bus_.name(); }
    std::size_t max_burst() const override { return bus_.max_burst(); }
    void read(std::uint8_t reg, std::span<std::uint8_t> out) override {
        std::lock_guard lock(mu_);
        run();
        bus_.read(reg, out);
    }
    void write(std::uint8_t reg, std::span<const std::uint8_t> data) override {
        std::lock_guard lock(mu_);
        run();
        bus_.write(reg, data);
    }

private:
    void run() {
        const std::int64_t now = mono_ns();
        if (last_ns_ != 0)
            model_.advance(static_cast<double>(now - last_ns_) * 1e-9, kStGyr, kStAcc, {}, 30);
        last_ns_ = now;
    }
    models::InvMpuModel& model_;
    models::ModelBus bus_;
    std::mutex& mu_;
    std::int64_t& last_ns_;
};

struct StBusRig {
    StBusRig() {
        const auto& entry = chips::find_chip("mpu6500");
        BusDevice::ChipFactory make = [this, &entry] {
            chips::ChipArgs a;
            a.bus = std::make_unique<RealTimeBus>(model, mu, last_ns);
            return entry.make(std::move(a));
        };
        DeviceInfo info;
        info.uri = "i2c:/dev/i2c-1?chip=mpu6500";
        info.driver = "i2c";
        dev = std::make_unique<BusDevice>(info, BusLoopOptions{}, make);
    }
    // Samples until `n` more arrived (or 20 s passed).
    std::vector<Sample> collect(std::size_t n) {
        std::vector<Sample> got;
        const auto limit = std::chrono::steady_clock::now() + 20s;
        while (got.size() < n && std::chrono::steady_clock::now() < limit) q.pop_all(got, 50ms);
        return got;
    }
    models::InvMpuModel model{models::InvMpuModelChip::mpu6500};
    std::mutex mu;
    std::int64_t last_ns = 0;
    SampleQueue q{4096};
    std::unique_ptr<BusDevice> dev;
};

SelfTestResult st_wait(std::future<SelfTestResult>& f) {
    if (f.wait_for(30s) != std::future_status::ready) throw std::runtime_error("no result");
    return f.get();
}

TEST(BusSelfTest, TheReaderRunsItAndStreamsOn) {
    StBusRig rig;
    rig.dev->start({&rig.q, 0, {}});
    ASSERT_FALSE(rig.collect(5).empty());
    std::promise<SelfTestResult> p;
    auto f = p.get_future();
    rig.dev->self_test([&p](SelfTestResult r) { p.set_value(std::move(r)); });
    // One at a time.
    EXPECT_THROW(rig.dev->self_test([](SelfTestResult) {}), DeviceError);
    const SelfTestResult r = st_wait(f);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.chip, "mpu6500");
    EXPECT_TRUE(r.passed());
    EXPECT_EQ(r.checks.size(), 9u);
    // Streaming goes on at the user's scale: level, no self-test force in the samples.
    std::vector<Sample> before;
    rig.q.pop_all(before, 0ms);  // what came before and during the test
    const auto after = rig.collect(20);
    ASSERT_GE(after.size(), 20u);
    EXPECT_NEAR(after.back().acc[2], kStandardGravity, 0.05);
    EXPECT_NEAR(after.back().gyr[0], 0.01, 0.005);
    EXPECT_EQ(rig.dev->status().state, DeviceState::running);
    rig.dev->stop();
}

TEST(BusSelfTest, ControlsAnswerAtOnceMeanwhile) {
    StBusRig rig;
    rig.dev->start({&rig.q, 0, {}});
    ASSERT_FALSE(rig.collect(3).empty());
    const ControlValue odr = rig.dev->get_control("odr");
    std::promise<SelfTestResult> p;
    auto f = p.get_future();
    rig.dev->self_test([&p](SelfTestResult r) { p.set_value(std::move(r)); });
    bool refused = false;
    auto slowest = std::chrono::steady_clock::duration::zero();
    while (f.wait_for(5ms) != std::future_status::ready) {
        const auto t0 = std::chrono::steady_clock::now();
        EXPECT_EQ(rig.dev->get_control("odr"), odr);  // the snapshot, not a wait for the lock
        EXPECT_EQ(rig.dev->controls().size(), 4u);
        try {
            rig.dev->set_control("odr", odr);
        } catch (const DeviceError& e) {
            refused = refused || std::string(e.what()).find("self-test") != std::string::npos;
        }
        slowest = std::max(slowest, std::chrono::steady_clock::now() - t0);
    }
    EXPECT_TRUE(refused);  // the test runs ~0.5 s: some of the calls fell inside it
    EXPECT_LT(slowest, 200ms);
    EXPECT_TRUE(f.get().passed());
    rig.dev->set_control("odr", odr);  // and afterwards as before
    rig.dev->stop();
}

TEST(BusSelfTest, AFailingChipIsReportedNotThrown) {
    StBusRig rig;
    rig.model.st_gain[3] = 0.2;  // gyro x
    rig.dev->start({&rig.q, 0, {}});
    std::promise<SelfTestResult> p;
    auto f = p.get_future();
    rig.dev->self_test([&p](SelfTestResult r) { p.set_value(std::move(r)); });
    const SelfTestResult r = st_wait(f);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_FALSE(r.passed());
    ASSERT_FALSE(r.checks.empty());
    EXPECT_EQ(r.checks[0].name, "gyro_x");
    EXPECT_FALSE(r.checks[0].passed);
    rig.dev->stop();
}

TEST(BusSelfTest, ANotStartedOrStoppedDeviceSaysSo) {
    StBusRig rig;
    EXPECT_THROW(rig.dev->self_test([](SelfTestResult) {}), DeviceError);  // not open yet
    rig.dev->start({&rig.q, 0, {}});
    rig.dev->stop();
    EXPECT_THROW(rig.dev->self_test([](SelfTestResult) {}), DeviceError);  // closed
}

}  // namespace
}  // namespace imud
