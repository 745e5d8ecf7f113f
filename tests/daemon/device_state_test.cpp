// A device's own state (Device::saved_state: the BNO055's calibration profile) goes into the
// state file under "device" and comes back through restore_state() before the next start();
// a device's own attitude reaches the report.
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "daemon/device_manager.hpp"
#include "daemon/state_store.hpp"

namespace imud {
namespace {

using namespace std::chrono_literals;

// Records what it was given and when; saves "profile-<n>" where n counts its runs.
class StatefulDevice : public Device {
public:
    StatefulDevice(std::vector<std::string>& log, std::string save)
        : log_(log), save_(std::move(save)) {
        info_.uri = "stateful:";
        info_.driver = "stateful";
        info_.stable_id = "stateful-test";
        info_.rate_hz = 100;
    }
    const DeviceInfo& info() const override { return info_; }
    void restore_state(const std::string& s) override { log_.push_back("restore " + s); }
    std::string saved_state() const override { return save_; }
    void start(const DeviceContext& ctx) override {
        log_.push_back("start");
        Sample s;
        s.device = ctx.slot;
        s.t_ns = 1'000'000'000;
        s.acc = {0, 0, 9.81};
        s.dev_quat = {0.5, 0.5, -0.5, 0.5};
        s.valid = kHasAcc | kHasGyr | kHasDevQuat;
        ctx.queue->push(s);
    }
    void stop() override {}
    DeviceStatus status() const override { return {DeviceState::running, ""}; }
    std::map<std::string, std::uint64_t> stats() const override { return {}; }

private:
    std::vector<std::string>& log_;
    std::string save_;
    DeviceInfo info_;
};

TEST(DeviceState, SavedUnderDeviceAndRestoredBeforeTheNextStart) {
    char tmpl[] = "/tmp/imud-devstate-XXXXXX";
    const std::string dir = mkdtemp(tmpl);
    StateStore store(dir);
    SampleQueue queue(64);
    std::vector<std::string> log;
    {
        DeviceManager mgr(queue, &store, {});
        mgr.add(DeviceConfig::of_uri("stateful:", "d"), {},
                std::make_unique<StatefulDevice>(log, "profile-1"));
        std::vector<Sample> batch;
        queue.pop_all(batch, 0ms);
        ASSERT_EQ(batch.size(), 1u);
        std::vector<ipc::SampleReport> got;
        mgr.run_batch(batch, [&](const ipc::SampleReport& r, double) { got.push_back(r); });
        ASSERT_EQ(got.size(), 1u);
        EXPECT_TRUE(got[0].has_device_quat);
        EXPECT_EQ(got[0].device_quat, (std::array<double, 4>{0.5, 0.5, -0.5, 0.5}));
        ASSERT_TRUE(mgr.remove("d"));
    }
    std::ifstream f(store.path_for("stateful-test"));
    const auto doc = nlohmann::json::parse(f);
    EXPECT_EQ(doc.at("device"), "profile-1");
    EXPECT_TRUE(doc.contains("estimator"));
    EXPECT_EQ(store.load_device("stateful-test"), "profile-1");
    EXPECT_EQ(store.load_device("another-device"), "");

    log.clear();
    DeviceManager mgr(queue, &store, {});
    mgr.add(DeviceConfig::of_uri("stateful:", "d"), {}, std::make_unique<StatefulDevice>(log, ""));
    EXPECT_EQ(log, (std::vector<std::string>{"restore profile-1", "start"}));
    std::filesystem::remove_all(dir);
}

TEST(DeviceState, ADeviceValueOfAnotherTypeIsIgnored) {
    char tmpl[] = "/tmp/imud-devstate-XXXXXX";
    const std::string dir = mkdtemp(tmpl);
    StateStore store(dir);
    for (const char* device : {"42", "{\"a\":1}", "null"}) {
        std::ofstream(store.path_for("x"))
            << R"({"format":"imud-estimator-state","version":1,)"
            << R"("stable_id":"x","method":"hybrid","device":)" << device << "}";
        EXPECT_EQ(store.load_device("x"), "") << device;
    }
    std::ofstream(store.path_for("x")) << R"({"format":"imud-estimator-state","version":1,)"
                                       << R"("stable_id":"x","device":"profile"})";
    EXPECT_EQ(store.load_device("x"), "profile");  // the same file with a string: taken
    std::ofstream(store.path_for("x")) << R"({"format":"imud-estimator-state","version":1,)"
                                       << R"("stable_id":"y","device":"profile"})";
    EXPECT_EQ(store.load_device("x"), "");  // another device's file
    std::ofstream(store.path_for("x")) << "not json";
    EXPECT_EQ(store.load_device("x"), "");
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace imud
