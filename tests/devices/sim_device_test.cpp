#include "devices/sim/sim_device.hpp"

#include <gtest/gtest.h>

#include "devices/registry.hpp"
#include "test_util.hpp"

namespace imud {
namespace {

using namespace std::chrono_literals;
using test::mono_now_ns;

// Pops until `n` samples arrived (or a generous deadline passes).
std::vector<Sample> collect(SampleQueue& q, std::size_t n) {
    std::vector<Sample> out;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (out.size() < n && std::chrono::steady_clock::now() < deadline) q.pop_all(out, 100ms);
    return out;
}

TEST(SimDevice, DeliversIncreasingSamplesOnClockMonotonic) {
    SimConfig c;
    c.rate_hz = 2000;
    SimDevice dev(c, "sim:?rate=2000");
    SampleQueue q(1 << 16);
    test::StatusLog log;
    const std::int64_t before = mono_now_ns();
    dev.start({&q, 3, log.callback()});
    const auto got = collect(q, 1000);
    const std::int64_t after = mono_now_ns();
    ASSERT_GE(got.size(), 1000u);
    EXPECT_TRUE(log.wait_for(DeviceState::running));
    EXPECT_EQ(got.front().seq, 0u);
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].device, 3u);
        EXPECT_GE(got[i].t_ns, before);
        EXPECT_LE(got[i].t_ns, after);  // never stamped in the future
        if (i > 0) {
            ASSERT_EQ(got[i].seq, got[i - 1].seq + 1);
            ASSERT_EQ(got[i].t_ns - got[i - 1].t_ns, 500'000);  // exact spacing at 2 kHz
        }
    }
    dev.stop();
    EXPECT_EQ(dev.status().state, DeviceState::stopped);
    EXPECT_TRUE(log.wait_for(DeviceState::stopped));
    // stop() joined the thread: nothing arrives any more.
    std::vector<Sample> rest;
    q.pop_all(rest, 0ms);
    const auto delivered = got.size() + rest.size();
    EXPECT_EQ(dev.stats().at("samples"), delivered);
    EXPECT_EQ(q.pop_all(rest, 50ms), 0u);
    dev.stop();  // idempotent
}

// batch_ms paces like a FIFO read at a watermark: few wake-ups, every sample still stamped at
// its own instant (issue 14: a wake-up per sample was most of an idle daemon's CPU).
TEST(SimDevice, EmitsInBatchesOfBatchMs) {
    SimConfig c;
    c.rate_hz = 1000;
    c.batch_ms = 20;
    SimDevice dev(c, "sim:?batch_ms=20");
    SampleQueue q(1 << 16);
    test::StatusLog log;
    dev.start({&q, 0, log.callback()});
    const auto got = collect(q, 400);
    dev.stop();
    ASSERT_GE(got.size(), 400u);
    for (std::size_t i = 1; i < got.size(); ++i)
        ASSERT_EQ(got[i].t_ns - got[i - 1].t_ns, 1'000'000);  // exact spacing at 1 kHz
    const auto wakeups = dev.stats().at("wakeups");
    const auto samples = dev.stats().at("samples");
    // 20 samples per wake-up when on time; a loaded machine only makes batches bigger.
    EXPECT_LE(wakeups, samples / 20 + 2) << samples << " samples";
}

TEST(SimDevice, BatchMsIsCheckedAtTheUri) {
    EXPECT_THROW(make_device("sim:?batch_ms=0"), UriError);
    EXPECT_THROW(make_device("sim:?batch_ms=5000"), UriError);
    EXPECT_NO_THROW(make_device("sim:?batch_ms=1"));
}

TEST(SimDevice, SamplesMatchTheModel) {
    SimConfig c;
    c.seed = 11;
    SimDevice dev(c, "sim:?seed=11");
    SampleQueue q(1 << 14);
    dev.start({&q, 0, {}});
    const auto got = collect(q, 200);
    dev.stop();
    ASSERT_GE(got.size(), 200u);
    SimModel m(c);
    const std::int64_t start = got.front().t_ns;  // model time 0
    for (std::size_t i = 0; i < 200; ++i) {
        const Sample s = m.next();
        ASSERT_EQ(got[i].t_ns - start, s.t_ns);
        ASSERT_EQ(got[i].gyr, s.gyr);
        ASSERT_EQ(got[i].mag, s.mag);
        ASSERT_EQ(got[i].valid, s.valid);
    }
}

TEST(SimDevice, SamplingFrequencyChangesLive) {
    SimConfig c;
    c.rate_hz = 1000;
    SimDevice dev(c, "sim:");
    SampleQueue q(1 << 16);
    dev.start({&q, 0, {}});
    collect(q, 50);
    dev.set_control("sampling_frequency", 4000.0);
    EXPECT_EQ(std::get<double>(dev.get_control("sampling_frequency")), 4000.0);
    EXPECT_DOUBLE_EQ(dev.info().rate_hz, 4000);
    // After the change the spacing becomes 250 µs; find it among the next samples.
    const auto got = collect(q, 200);
    dev.stop();
    ASSERT_GE(got.size(), 200u);
    const auto& a = got[got.size() - 2];
    const auto& b = got.back();
    EXPECT_EQ(b.t_ns - a.t_ns, 250'000);
    EXPECT_EQ(b.seq, a.seq + 1);
}

TEST(SimDevice, ControlsAreCheckedAndNamed) {
    SimDevice dev(SimConfig{}, "sim:");
    const auto cs = dev.controls();
    ASSERT_EQ(cs.size(), 3u);
    EXPECT_EQ(cs[0].name, "sampling_frequency");
    EXPECT_EQ(std::get<double>(cs[0].def), 1000.0);
    EXPECT_EQ(
        std::get<double>(SimDevice(SimConfig{.rate_hz = 250}, "sim:?rate=250").controls()[0].def),
        250.0);
    auto err = [&](const std::string& name, const ControlValue& v) {
        try {
            dev.set_control(name, v);
        } catch (const DeviceError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(err("sampling_frequency", 9000.0)
                  .find("'sampling_frequency': 9000 is out of range [1, 8000] Hz"),
              std::string::npos);
    EXPECT_NE(err("sampling_frequency", std::string("fast")).find("expected a number"),
              std::string::npos);
    EXPECT_NE(
        err("profile", std::string("dance")).find("expected one of still, turns, mixed, motion"),
        std::string::npos);
    EXPECT_NE(
        err("rate", 1.0)
            .find("unknown control 'rate' (known: sampling_frequency, profile, mag_disturbance)"),
        std::string::npos);
    EXPECT_EQ(err("profile", std::string("still")), "");
    EXPECT_EQ(std::get<std::string>(dev.get_control("profile")), "still");
    EXPECT_EQ(err("mag_disturbance", std::int64_t{1}), "");  // 0/1 accepted for booleans
    EXPECT_TRUE(std::get<bool>(dev.get_control("mag_disturbance")));
    EXPECT_EQ(err("sampling_frequency", std::int64_t{500}), "");  // integer accepted for a real
    EXPECT_THROW(dev.get_control("nope"), DeviceError);
}

TEST(SimDevice, InfoFromConfig) {
    auto dev = make_device("sim:?seed=77&mag=0&rate=250");
    EXPECT_EQ(dev->info().driver, "sim");
    EXPECT_EQ(dev->info().stable_id, "sim-77");
    EXPECT_FALSE(dev->info().has_mag);
    EXPECT_DOUBLE_EQ(dev->info().rate_hz, 250);
    EXPECT_EQ(dev->info().uri, "sim:?seed=77&mag=0&rate=250");
    EXPECT_EQ(dev->status().state, DeviceState::opening);
    SampleQueue q(16);
    EXPECT_THROW(dev->start({nullptr, 0, {}}), DeviceError);
    dev->start({&q, 0, {}});
    EXPECT_THROW(dev->start({&q, 0, {}}), DeviceError);  // already running
    dev->stop();
}

TEST(Registry, KnowsSchemesAndNamesUnknownOnes) {
    const auto schemes = device_schemes();
    EXPECT_NE(std::find(schemes.begin(), schemes.end(), "sim"), schemes.end());
    EXPECT_NE(std::find(schemes.begin(), schemes.end(), "replay"), schemes.end());
    try {
        make_device("foo:bar");
        FAIL() << "no error";
    } catch (const UriError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("unknown scheme 'foo' (known: sim, replay"), std::string::npos) << m;
    }
    const auto backends = device_backends();
    ASSERT_EQ(backends.size(), schemes.size());
    for (std::size_t i = 0; i < backends.size(); ++i) {
        EXPECT_EQ(backends[i].scheme, schemes[i]);
        EXPECT_NE(backends[i].summary.find(schemes[i] + ":"), std::string::npos);  // has an example
    }
    EXPECT_THROW(make_device("sim:?rate=abc"), UriError);
    EXPECT_THROW(make_device("replay:"), UriError);
}

TEST(DeviceState, Names) {
    EXPECT_STREQ(device_state_name(DeviceState::running), "running");
    EXPECT_STREQ(device_state_name(DeviceState::ended), "ended");
    EXPECT_STREQ(device_state_name(DeviceState::vanished), "vanished");
    EXPECT_STREQ(control_type_name(ControlInfo::Type::menu), "menu");
}

}  // namespace
}  // namespace imud
