// ?SELFTEST in the daemon (daemon/self_test_request.*): the request is handed to the device and
// answered later through the reply, from the device's own thread; a device without a self-test,
// an unknown device or bad arguments are one ERROR each, at once.
#include "daemon/self_test_request.hpp"

#include <chrono>
#include <future>
#include <limits>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ipc/request.hpp"

namespace imud {
namespace {

using namespace std::chrono_literals;

// A device whose chip self-test answers from a thread of its own, as BusDevice's reader does.
class SelfTestingDevice : public Device {
public:
    explicit SelfTestingDevice(bool has_test) : has_test_(has_test) {
        info_.uri = has_test ? "fake:?chip=1" : "fake:";
        info_.driver = "fake";
        info_.stable_id = info_.uri;
        info_.rate_hz = 100;
    }
    ~SelfTestingDevice() override {
        if (worker_.joinable()) worker_.join();
    }
    const DeviceInfo& info() const override { return info_; }
    void start(const DeviceContext&) override {}
    void stop() override {}
    DeviceStatus status() const override { return {DeviceState::running, ""}; }
    std::map<std::string, std::uint64_t> stats() const override { return {}; }
    void self_test(SelfTestDone done) override {
        if (!has_test_) Device::self_test(std::move(done));  // the default: throws
        worker_ = std::thread([done = std::move(done)] {
            SelfTestResult r;
            r.chip = "mpu9250";
            r.method = "test";
            r.checks.push_back(self_test_check("gyro_x", 0.9, 0.5,
                                               std::numeric_limits<double>::infinity(), "ratio"));
            r.checks.push_back(self_test_check("accel_x", 1.7, 0.5, 1.5, "ratio"));
            done(std::move(r));
        });
    }

private:
    DeviceInfo info_;
    bool has_test_;
    std::thread worker_;
};

struct StReq {
    StReq() {
        for (const bool chip : {true, false}) {
            DeviceConfig c;
            c.uri = chip ? "fake:?chip=1" : "fake:";
            c.name = chip ? "chip" : "plain";
            mgr.add(c, {}, std::make_unique<SelfTestingDevice>(chip));
        }
    }
    // The one reply to `line`, waited for up to 10 s.
    nlohmann::json ask(const std::string& line) {
        auto parsed = ipc::parse_request(line, 4096);
        const auto* r = std::get_if<ipc::Request>(&parsed);
        if (!r) throw std::runtime_error("bad request line");
        auto p = std::make_shared<std::promise<std::string>>();
        auto f = p->get_future();
        EXPECT_TRUE(handle_self_test(mgr, *r, [p](std::vector<std::string> lines) {
            p->set_value(lines.size() == 1 ? lines[0] : "several lines");
        }));
        if (f.wait_for(10s) != std::future_status::ready) throw std::runtime_error("no reply");
        return nlohmann::json::parse(f.get());
    }
    SampleQueue queue{64};
    DeviceManager mgr{queue, nullptr, {}};
};

TEST(SelfTestRequest, TheDeviceAnswersLaterWithOneCheckPerAxis) {
    StReq t;
    const auto j = t.ask(R"(?SELFTEST={"device":"chip"};)");
    EXPECT_EQ(j["class"], "SELFTEST");
    EXPECT_EQ(j["device"], "chip");
    EXPECT_EQ(j["chip"], "mpu9250");
    EXPECT_EQ(j["passed"], false);
    ASSERT_EQ(j["checks"].size(), 2u);
    EXPECT_EQ(j["checks"][0]["name"], "gyro_x");
    EXPECT_EQ(j["checks"][0]["passed"], true);
    EXPECT_FALSE(j["checks"][0].contains("high"));  // an open limit is left out, never null
    EXPECT_EQ(j["checks"][1]["high"], 1.5);
    EXPECT_EQ(j["checks"][1]["passed"], false);
}

TEST(SelfTestRequest, ErrorsComeAtOnce) {
    StReq t;
    auto msg = [&](const std::string& line) {
        const auto j = t.ask(line);
        EXPECT_EQ(j["class"], "ERROR") << j.dump();
        return j.value("message", std::string());
    };
    EXPECT_NE(msg(R"(?SELFTEST={"device":"plain"};)").find("no chip self-test"), std::string::npos);
    EXPECT_NE(msg(R"(?SELFTEST={"device":"nope"};)").find("no device 'nope'"), std::string::npos);
    EXPECT_NE(msg("?SELFTEST;").find("needs \"device\": there are 2"), std::string::npos);
    EXPECT_NE(msg(R"(?SELFTEST={"device":""};)").find("non-empty string"), std::string::npos);
    EXPECT_NE(msg(R"(?SELFTEST={"device":"chip","n":1};)").find("unknown key \"n\""),
              std::string::npos);
}

}  // namespace
}  // namespace imud
