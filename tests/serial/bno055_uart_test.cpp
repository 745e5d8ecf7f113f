// The BNO055 UART protocol: the pure frames, and `serial:...?protocol=bno055` through a real
// pseudo-terminal with the register model playing the chip.
#include "devices/serial/bno055_uart.hpp"

#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "devices/registry.hpp"
#include "devices/sample_queue.hpp"
#include "devices/serial/bno055_uart_bus.hpp"
#include "tests/serial/bno055_uart_player.hpp"

namespace imud {
namespace {

namespace u = serial::bno055_uart;
using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

TEST(Bno055UartFrames, Requests) {
    EXPECT_EQ(u::read_request(0x08, 51), (Bytes{0xaa, 0x01, 0x08, 51}));
    const Bytes data{0x0c};
    EXPECT_EQ(u::write_request(0x3d, data), (Bytes{0xaa, 0x00, 0x3d, 0x01, 0x0c}));
    EXPECT_THROW(u::read_request(0, 0), std::invalid_argument);
    EXPECT_THROW(u::read_request(0, 129), std::invalid_argument);
}

TEST(Bno055UartFrames, ResponsesInAnySplitAfterGarbage) {
    const Bytes stream{0x00, 0x55, 0xbb, 0x03, 0x01, 0x02, 0x03, 0xee, 0x07};
    for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
        u::ResponseParser p;
        std::vector<u::Response> got;
        for (auto piece : {std::span(stream).first(cut), std::span(stream).subspan(cut)}) {
            while (!piece.empty()) {
                std::size_t used = 0;
                auto r = p.feed(piece, used);
                if (r) got.push_back(*r);
                piece = piece.subspan(used);
            }
        }
        ASSERT_EQ(got.size(), 2u) << cut;
        EXPECT_TRUE(got[0].is_data);
        EXPECT_EQ(got[0].data, (Bytes{1, 2, 3}));
        EXPECT_FALSE(got[1].is_data);
        EXPECT_EQ(got[1].status, u::kBusOverRun);
        EXPECT_EQ(p.garbage_bytes(), 2u);
    }
    EXPECT_EQ(u::status_name(0x07), "BUS_OVER_RUN_ERROR");
    EXPECT_EQ(u::status_name(0x3c), "status 0x3c");
}

TEST(Bno055UartFrames, AZeroLengthIsNotAHeader) {
    u::ResponseParser p;
    const Bytes s{0xbb, 0x00, 0xee, 0x01};
    std::size_t used = 0;
    auto r = p.feed(s, used);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, u::kWriteSuccess);
    EXPECT_EQ(p.garbage_bytes(), 2u);
    // A BB whose "length" is the EE of the real response: only the BB is garbage.
    u::ResponseParser q;
    const Bytes t{0xbb, 0xee, 0x03};
    r = q.feed(t, used);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, u::kWriteFail);
    EXPECT_EQ(q.garbage_bytes(), 1u);
}

TEST(Bno055UartBus, ReadsWritesAndRetriesOverRunThroughAPty) {
    test::Bno055UartPlayer chip;
    serial::Bno055UartBus bus(chip.path, 115200);
    EXPECT_EQ(bus.read_u8(0x00), 0xa0);
    chip.over_run_next = 2;
    bus.write_u8(0x3b, 0x02);  // CONFIG mode at reset: taken
    EXPECT_EQ(bus.retries(), 2u);
    chip.with_model([](models::Bno055Model& m) { EXPECT_EQ(m.peek(0x3b), 0x02); });
    std::array<std::uint8_t, 4> id{};
    bus.read(0x00, id);
    EXPECT_EQ(id, (std::array<std::uint8_t, 4>{0xa0, 0xfb, 0x32, 0x0f}));
    chip.over_run_next = 10;  // more than the bus retries
    try {
        bus.read_u8(0x00);
        ADD_FAILURE() << "no error";
    } catch (const bus::BusError& e) {
        EXPECT_NE(std::string(e.what()).find("BUS_OVER_RUN_ERROR"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(chip.path), std::string::npos) << e.what();
    }
}

TEST(Bno055UartDevice, NdofSamplesThroughThePty) {
    test::Bno055UartPlayer chip;
    const Vec3d acc{0.3, -0.2, 9.8}, gyr{0.05, 0.1, -0.15}, mag{22, 3, -41};
    const double h = std::sqrt(0.5);
    chip.over_run_next = 1;  // the chip busy once: asked again, counted
    auto dev = make_device("serial:" + chip.path + "?protocol=bno055&mode=ndof&rate=50");
    EXPECT_EQ(dev->info().driver, "serial");
    EXPECT_EQ(dev->info().stable_id, "serial-" + chip.path + "-bno055");
    SampleQueue queue(256);
    DeviceContext ctx;
    ctx.queue = &queue;
    dev->start(ctx);  // probes: CONFIG, units, NDOF
    chip.with_model([&](models::Bno055Model& m) {
        EXPECT_EQ(m.mode(), 0x0c);
        EXPECT_EQ(m.early_writes, 0);
        m.set_readings(acc, gyr, mag, 24, {h, h, 0, 0});
        m.calib_stat = 0x3f;  // gyr, acc, mag 3; sys 0
    });
    std::vector<Sample> got;
    const auto until = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < until) {
        queue.pop_all(got, 100ms);
        bool fresh = false;
        for (const auto& s : got)
            fresh = fresh || (s.has(kHasDevQuat) && std::abs(s.dev_quat[1] - h) < 1e-3);
        if (fresh && got.size() >= 3) break;
    }
    dev->stop();
    ASSERT_GE(got.size(), 3u);
    const Sample& s = got.back();
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(s.acc[i], acc[i], 0.5 / 100);
        EXPECT_NEAR(s.gyr[i], gyr[i], 0.5 / 900);
        EXPECT_NEAR(s.mag[i], mag[i], 0.5 / 16);
    }
    ASSERT_TRUE(s.has(kHasDevQuat));
    EXPECT_NEAR(s.dev_quat[0], h, 0.5 / 16384);
    EXPECT_NEAR(s.dev_quat[1], h, 0.5 / 16384);
    const auto st = dev->stats();
    EXPECT_EQ(st.at("calib_mag"), 3u);
    EXPECT_EQ(st.at("calib_sys"), 0u);
    EXPECT_GE(st.at("uart_retries"), 1u);  // the player's BUS_OVER_RUN at the start
    EXPECT_EQ(st.at("uart_garbage_bytes"), 0u);
}

TEST(Bno055UartDevice, BadKeysAreRefused) {
    EXPECT_THROW(make_device("serial:/dev/null?protocol=bno055&mode=imu"), UriError);
    EXPECT_THROW(make_device("serial:/dev/null?protocol=bno055&columns=gx"), UriError);
}

}  // namespace
}  // namespace imud
