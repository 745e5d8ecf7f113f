// DeviceManager: a device's open runs without the table lock, so a slow or hung open stalls
// neither the estimator thread nor the listings, and the samples it pushes meanwhile are kept.
// And the reports' wall-clock time across a clock step.
#include "daemon/device_manager.hpp"

#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

namespace imud {
namespace {

using namespace std::chrono_literals;

// A device whose start() pushes `early` samples, then waits until the test opens the gate:
// a serial port that blocks in open, a hung bus, a slow USB node.
class GatedDevice : public Device {
public:
    explicit GatedDevice(int early) : early_(early) {
        info_.uri = "gated:";
        info_.driver = "gated";
        info_.stable_id = "gated-test";
        info_.rate_hz = 100;
    }
    const DeviceInfo& info() const override { return info_; }
    void start(const DeviceContext& ctx) override {
        for (int i = 0; i < early_; ++i) {
            Sample s;
            s.device = ctx.slot;
            s.seq = static_cast<std::uint64_t>(i);
            s.t_ns = 1'000'000'000 + std::int64_t{i} * 10'000'000;
            s.acc = {0, 0, 9.81};
            s.valid = kHasAcc | kHasGyr;
            ctx.queue->push(s);
        }
        std::unique_lock lock(mu_);
        started_ = true;
        cv_.notify_all();
        cv_.wait(lock, [this] { return open_; });
    }
    void stop() override {}
    DeviceStatus status() const override { return {DeviceState::running, ""}; }
    std::map<std::string, std::uint64_t> stats() const override { return {}; }

    void wait_started() {
        std::unique_lock lock(mu_);
        cv_.wait(lock, [this] { return started_; });
    }
    void open_gate() {
        std::lock_guard lock(mu_);
        open_ = true;
        cv_.notify_all();
    }

private:
    const int early_;
    DeviceInfo info_;
    std::mutex mu_;
    std::condition_variable cv_;
    bool started_ = false, open_ = false;
};

TEST(DeviceManager, AnOpenInProgressBlocksNeitherListingsNorTheEstimator) {
    SampleQueue queue(1024);
    DeviceManager mgr(queue, nullptr, {});
    auto dev = std::make_unique<GatedDevice>(5);
    GatedDevice* gated = dev.get();
    auto added = std::async(std::launch::async, [&] {
        return mgr.add(DeviceConfig::of_uri("gated:", "slow"), {}, std::move(dev));
    });
    gated->wait_started();

    // The table answers while start() is still inside: list() used to wait on the lock.
    auto listed = std::async(std::launch::async, [&] { return mgr.list(); });
    ASSERT_EQ(listed.wait_for(5s), std::future_status::ready) << "list() waits on the open";
    EXPECT_TRUE(listed.get().empty()) << "a device that is still opening is not listed";
    EXPECT_FALSE(mgr.find("slow"));

    // The estimator thread takes the early samples without running them yet.
    std::vector<Sample> batch;
    queue.pop_all(batch, 0ms);
    ASSERT_EQ(batch.size(), 5u);
    std::vector<std::uint64_t> published;
    auto publish = [&](const ipc::SampleReport& r, double) { published.push_back(r.seq); };
    auto ran = std::async(std::launch::async, [&] { mgr.run_batch(batch, publish); });
    ASSERT_EQ(ran.wait_for(5s), std::future_status::ready) << "run_batch waits on the open";
    EXPECT_TRUE(published.empty());

    gated->open_gate();
    ASSERT_EQ(added.wait_for(5s), std::future_status::ready);
    const DeviceView v = added.get();
    EXPECT_EQ(v.name, "slow");
    mgr.run_batch({}, publish);  // the next batch runs what arrived during the open, in order
    EXPECT_EQ(published, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
    ASSERT_EQ(mgr.list().size(), 1u);
    EXPECT_EQ(mgr.list()[0].samples, 5u);
    EXPECT_EQ(mgr.list()[0].dropped, 0u);
}

TEST(DeviceManager, ANameReservedByAnOpenIsNotGivenTwice) {
    SampleQueue queue(64);
    DeviceManager mgr(queue, nullptr, {});
    auto first = std::make_unique<GatedDevice>(0);
    GatedDevice* gated = first.get();
    auto added = std::async(std::launch::async, [&] {
        return mgr.add(DeviceConfig::of_uri("gated:"), {}, std::move(first));
    });
    gated->wait_started();
    auto second = std::make_unique<GatedDevice>(0);
    second->open_gate();
    const DeviceView v2 = mgr.add(DeviceConfig::of_uri("gated:"), {}, std::move(second));
    gated->open_gate();
    const DeviceView v1 = added.get();
    EXPECT_NE(v1.name, v2.name);
}

TEST(DeviceManager, EmptyNameMatchesNoDevice) {
    SampleQueue queue(64);
    DeviceManager mgr(queue, nullptr, {});
    auto dev = std::make_unique<GatedDevice>(0);
    dev->open_gate();
    mgr.add(DeviceConfig::of_uri("gated:"), {}, std::move(dev));  // its path is ""
    EXPECT_FALSE(mgr.find(""));
    EXPECT_FALSE(mgr.remove(""));
    EXPECT_EQ(mgr.list().size(), 1u);
}

// The reports' wall-clock time through a step of a fake realtime clock: t_ns goes on as the
// device stamped it, `time` follows the step from the step on.
TEST(DeviceManager, AClockStepMovesTheTimeOfLaterSamplesAndNeverTNs) {
    constexpr std::int64_t kMs = 1'000'000, kS = 1'000'000'000;
    std::int64_t mono = 1'015 * kMs, offset = 1'798'000'000 * kS;
    WallClock::Source fake{[&] { return mono; }, [&] { return mono + offset; }, {}};
    SampleQueue queue(64);
    DeviceManager mgr(queue, nullptr, {}, fake);
    auto dev = std::make_unique<GatedDevice>(4);  // t_ns 1.00, 1.01, 1.02, 1.03 s
    dev->open_gate();
    mgr.add(DeviceConfig::of_uri("gated:", "g"), {}, std::move(dev));
    std::vector<Sample> batch;
    queue.pop_all(batch, 0ms);
    ASSERT_EQ(batch.size(), 4u);
    std::vector<ipc::SampleReport> got;
    auto publish = [&](const ipc::SampleReport& r, double) { got.push_back(r); };

    mgr.run_batch({batch[0], batch[1]}, publish);  // read at 1.015 s
    const std::int64_t before = offset;
    offset += 5 * kS;  // date -s: five seconds ahead
    mono = 1'035 * kMs;
    mgr.run_batch({batch[2], batch[3]}, publish);  // sees the step: dated at 1.025 s
    ASSERT_EQ(got.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(got[i].t_ns, batch[i].t_ns) << i;
    EXPECT_EQ(got[0].realtime_ns, batch[0].t_ns + before);
    EXPECT_EQ(got[1].realtime_ns, batch[1].t_ns + before);
    EXPECT_EQ(got[2].realtime_ns, batch[2].t_ns + before);  // before the step, though mapped after
    EXPECT_EQ(got[3].realtime_ns, batch[3].t_ns + before + 5 * kS);
    EXPECT_EQ(got[3].tai_offset_s, 0);  // the fake knows no TAI offset
}

}  // namespace
}  // namespace imud
