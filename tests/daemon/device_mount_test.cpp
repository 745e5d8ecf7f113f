// DeviceManager applies a device's mount to acc, gyro and mag before the estimator, reports
// lin_acc, shows the mount in its view, and adds nothing when the mount is refused.
#include <gtest/gtest.h>

#include "daemon/device_manager.hpp"
#include "daemon/mount_config.hpp"
#include "devices/uri.hpp"

namespace imud {
namespace {

// Level and still, x pointing north: pushes `n` samples from start().
class StillDevice : public Device {
public:
    explicit StillDevice(int n) : n_(n) {
        info_.uri = "still:";
        info_.driver = "still";
        info_.stable_id = "still-test";
        info_.rate_hz = 100;
    }
    const DeviceInfo& info() const override { return info_; }
    void start(const DeviceContext& ctx) override {
        for (int i = 0; i < n_; ++i) {
            Sample s;
            s.device = ctx.slot;
            s.seq = static_cast<std::uint64_t>(i);
            s.t_ns = 1'000'000'000 + std::int64_t{i} * 10'000'000;
            s.acc = {0, 0, 9.80665};
            s.gyr = {1e-4, 2e-4, 3e-4};  // small: no tilt from an unlearned bias
            s.mag = {20, 0, -40};
            s.valid = kHasAcc | kHasGyr | kHasMag;
            ctx.queue->push(s);
        }
    }
    void stop() override {}
    DeviceStatus status() const override { return {DeviceState::running, ""}; }
    std::map<std::string, std::uint64_t> stats() const override { return {}; }

private:
    const int n_;
    DeviceInfo info_;
};

std::vector<ipc::SampleReport> run(DeviceManager& mgr, SampleQueue& queue) {
    std::vector<Sample> batch;
    queue.pop_all(batch, std::chrono::milliseconds(0));
    std::vector<ipc::SampleReport> out;
    mgr.run_batch(batch, [&](const ipc::SampleReport& r, double) { out.push_back(r); });
    return out;
}

TEST(DeviceMount, SamplesAreTurnedBeforeTheEstimator) {
    SampleQueue queue(1024);
    DeviceManager mgr(queue, nullptr, {});
    DeviceConfig cfg = DeviceConfig::of_uri("still:?mag_mount=upside-down");
    cfg.mount = parse_mount("rot-z-90");
    const DeviceView v = mgr.add(cfg, {}, std::make_unique<StillDevice>(200));
    EXPECT_EQ(v.mount.imu, parse_mount("rot-z-90"));
    EXPECT_EQ(v.mount.mag, parse_mount("upside-down")) << "the URI's mag_mount with the config's";
    const auto reports = run(mgr, queue);
    ASSERT_EQ(reports.size(), 200u);
    const ipc::SampleReport& r = reports.back();
    // rot-z-90: (x, y, z) -> (-y, x, z); upside-down: (x, y, z) -> (-x, y, -z).
    EXPECT_NEAR(r.gyro[0], -2e-4, 1e-15);
    EXPECT_NEAR(r.gyro[1], 1e-4, 1e-15);
    EXPECT_NEAR(r.gyro[2], 3e-4, 1e-15);
    EXPECT_NEAR(r.acc[2], 9.80665, 1e-12);
    EXPECT_NEAR(r.mag[0], -20, 1e-12);
    EXPECT_NEAR(r.mag[2], 40, 1e-12);
    // Level and still: gravity removed leaves about nothing.
    EXPECT_TRUE(r.has_lin_acc);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.lin_acc[i], 0, 0.02) << "axis " << i;
}

TEST(DeviceMount, ARefusedMountAddsNothing) {
    SampleQueue queue(64);
    DeviceManager mgr(queue, nullptr, {});
    DeviceConfig twice = DeviceConfig::of_uri("still:?mount=rot-z-90");
    twice.mount = parse_mount("identity");
    EXPECT_THROW(mgr.add(twice, {}, std::make_unique<StillDevice>(1)), MountError);
    EXPECT_THROW(mgr.add(DeviceConfig::of_uri("still:?mount=1,0,0,0,1,0,0,0,-1"), {},
                         std::make_unique<StillDevice>(1)),
                 UriError);
    EXPECT_TRUE(mgr.list().empty());
    EXPECT_EQ(queue.size(), 0u) << "refused before the device started";
}

}  // namespace
}  // namespace imud
