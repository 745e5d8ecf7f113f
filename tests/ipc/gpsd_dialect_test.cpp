// The gpsd dialect on its own: gpsd's WATCH flags, the ATT object's fields and order, CR LF,
// the time format; and "HOST:PORT" parsing of the TCP listeners.
#include "ipc/gpsd/gpsd_dialect.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include <gtest/gtest.h>

#include "ipc/tcp_listen.hpp"

namespace imud::ipc {
namespace {

int free_port() {
    const int s = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    const bool ok = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                    getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0;
    close(s);
    if (!ok) throw std::system_error(errno, std::generic_category(), "free_port");
    return ntohs(a.sin_port);
}

const auto kKnown = [](const std::string& d) { return d == "sim0"; };

WatchSpec watch_ok(const gpsd::GpsdDialect& d, const std::string& args, WatchSpec from = {}) {
    auto r = d.watch(nlohmann::json::parse(args), from, kKnown);
    EXPECT_TRUE(std::holds_alternative<WatchSpec>(r)) << std::get<std::string>(r);
    return std::get<WatchSpec>(r);
}

std::string watch_error(const gpsd::GpsdDialect& d, const std::string& args) {
    auto r = d.watch(nlohmann::json::parse(args), WatchSpec{}, kKnown);
    EXPECT_TRUE(std::holds_alternative<std::string>(r));
    return std::holds_alternative<std::string>(r) ? std::get<std::string>(r) : "";
}

TEST(GpsdDialect, WatchFlagsAreKeptEchoedAndOnlyAttIsStreamed) {
    const gpsd::GpsdDialect d(10);
    const WatchSpec w = watch_ok(d, R"({"enable":true,"json":true,"raw":2,"pps":true})");
    EXPECT_TRUE(w.enable && w.attitude);
    EXPECT_FALSE(w.raw || w.corrected || w.bias);
    EXPECT_EQ(w.rate_hz, 10);
    const std::string reply = d.watch_reply(w, "{\"class\":\"DEVICES\",\"devices\":[]}\r\n");
    const auto second = reply.find("\r\n") + 2;
    EXPECT_EQ(reply.substr(0, second), "{\"class\":\"DEVICES\",\"devices\":[]}\r\n");
    const auto j = nlohmann::json::parse(reply.substr(second));
    EXPECT_EQ(j["class"], "WATCH");
    EXPECT_EQ(j["json"], true);
    EXPECT_EQ(j["pps"], true);
    EXPECT_EQ(j["nmea"], false);
    EXPECT_EQ(j["raw"], 2);
    // gpsd semantics: what a later WATCH does not name stays.
    const WatchSpec w2 = watch_ok(d, R"({"rate":2.5})", w);
    EXPECT_TRUE(w2.enable);
    EXPECT_EQ(w2.rate_hz, 2.5);
    EXPECT_EQ(w2.dialect_flags, w.dialect_flags);
}

TEST(GpsdDialect, BadWatchArgumentsAreErrorsNamingTheKey) {
    const gpsd::GpsdDialect d(10);
    EXPECT_NE(watch_error(d, R"({"enable":1})").find("enable"), std::string::npos);
    EXPECT_NE(watch_error(d, R"({"raw":3})").find("raw"), std::string::npos);
    EXPECT_NE(watch_error(d, R"({"rate":0})").find("rate"), std::string::npos);
    EXPECT_NE(watch_error(d, R"({"rate":1e7})").find("rate"), std::string::npos);
    EXPECT_NE(watch_error(d, R"({"nosuch":true})").find("nosuch"), std::string::npos);
    EXPECT_NE(watch_error(d, R"({"device":"imu9"})").find("imu9"), std::string::npos);
}

SampleReport sample(bool referenced) {
    SampleReport r;
    r.device = "sim0";
    r.t_ns = 1;
    r.acc = {0.1, -0.2, 9.8};
    r.gyro_corrected = {0.01, -0.02, 0.5};
    r.has_mag = referenced;
    r.mag = {20, 1, -40};
    r.pitch = 0.1;
    r.roll = -0.2;
    r.heading = r.mag_heading = 1.5;
    r.heading_ref = referenced ? imud::ipc::HeadingRef::magnetic : imud::ipc::HeadingRef::none;
    return r;
}

TEST(GpsdDialect, AttHasGpsdsNamesAndUnitsAndItsAdditionsLast) {
    SampleReport r = sample(true);
    r.realtime_ns = 1'765'000'000'123'999'999;  // truncated to the millisecond, not rounded
    const auto j = gpsd::att_object(r);
    std::vector<std::string> keys;
    for (const auto& [k, v] : j.items()) keys.push_back(k);
    ASSERT_GE(keys.size(), 4u);
    EXPECT_EQ((std::vector<std::string>{keys[0], keys[1], keys[2]}),
              (std::vector<std::string>{"class", "device", "time"}));
    // libgps stops at the first attribute it does not know: imud's own come last.
    EXPECT_EQ(keys[keys.size() - 2], "gyro_z");
    EXPECT_EQ(keys.back(), "mheading");
    EXPECT_EQ(j["time"], "2025-12-06T05:46:40.123Z");
    EXPECT_NEAR(j["pitch"].get<double>(), 5.7296, 1e-4);    // degrees
    EXPECT_NEAR(j["gyro_z"].get<double>(), 28.6479, 1e-4);  // deg/s
    EXPECT_NEAR(j["mheading"].get<double>(), 85.9437, 1e-4);
    EXPECT_EQ(j["mag_st"], "N");
    EXPECT_FALSE(j.contains("heading"));  // true north needs a declination
    EXPECT_EQ(gpsd::gpsd_line(j).substr(gpsd::gpsd_line(j).size() - 3), "}\r\n");
}

TEST(GpsdDialect, HeadingIsTrueNorthOnlyWithADeclination) {
    SampleReport r = sample(true);
    r.heading_ref = imud::ipc::HeadingRef::true_north;
    r.declination = 0.2;
    r.heading = 1.7;  // the daemon adds the declination to the magnetic 1.5
    r.realtime_ns = 1'765'000'000'123'000'000;
    const auto j = gpsd::att_object(r);
    EXPECT_NEAR(j["heading"].get<double>(), 97.4028, 1e-4);
    EXPECT_NEAR(j["mheading"].get<double>(), 85.9437, 1e-4);
    // gpsd's order: heading right after time, before mag_st.
    std::vector<std::string> keys;
    for (const auto& [k, v] : j.items()) keys.push_back(k);
    EXPECT_EQ(keys[3], "heading");
    EXPECT_EQ(keys[4], "mag_st");
    r.heading_ref = imud::ipc::HeadingRef::gyro;  // dead reckoning: neither is sent
    const auto g = gpsd::att_object(r);
    EXPECT_FALSE(g.contains("heading"));
    EXPECT_FALSE(g.contains("mheading"));
}

TEST(GpsdDialect, NoHeadingWhileUnreferenced) {
    const auto j = gpsd::att_object(sample(false));
    for (const char* k : {"heading", "mheading", "mag_st", "yaw", "mag_x"})
        EXPECT_FALSE(j.contains(k)) << k;
}

TEST(GpsdDialect, TimeIsTheSamplesOwnAndLeftOutWhileUnknown) {
    SampleReport r = sample(true);
    EXPECT_FALSE(gpsd::att_object(r).contains("time"));  // realtime_ns 0: unknown
    r.realtime_ns = -1;                                  // 1 ns before the epoch
    EXPECT_EQ(gpsd::att_object(r)["time"], "1969-12-31T23:59:59.999Z");
    r.realtime_ns = 1'798'218'603'123'456'789;
    const gpsd::GpsdDialect d(10);
    std::string out;
    d.encode(out, r, Stream::attitude);  // not the time of sending
    EXPECT_EQ(nlohmann::json::parse(out)["time"], "2026-12-25T17:10:03.123Z");
}

TEST(GpsdDialect, OnlyTheAttitudeStreamIsEncoded) {
    const gpsd::GpsdDialect d(10);
    for (Stream s : {Stream::raw, Stream::corrected, Stream::bias}) {
        std::string out;
        d.encode(out, sample(true), s);
        EXPECT_TRUE(out.empty());
    }
    std::string out;
    d.encode(out, sample(true), Stream::attitude);
    EXPECT_EQ(nlohmann::json::parse(out)["class"], "ATT");
    EXPECT_TRUE(d.overflow("sim0", 3).empty());
    EXPECT_EQ(d.error("no"), "{\"class\":\"ERROR\",\"message\":\"no\"}\r\n");
}

TEST(TcpAddress, HostPortAndBracketedV6) {
    EXPECT_EQ(parse_host_port("127.0.0.1:2947").host, "127.0.0.1");
    EXPECT_EQ(parse_host_port("[::1]:2947").host, "::1");
    EXPECT_EQ(parse_host_port("[::1]:2947").port, 2947u);
    EXPECT_EQ(parse_host_port("localhost:10110").port, 10110u);
    for (const char* bad :
         {"2947", "::1:2947", "[::1]2947", "host:", ":2947", "h:0", "h:65536", "h:12a", "[::1"})
        EXPECT_THROW(parse_host_port(bad), std::invalid_argument) << bad;
}

TEST(TcpAddress, ListensAndSaysWhyNot) {
    const int fd = listen_tcp("127.0.0.1:" + std::to_string(free_port()));
    ASSERT_GE(fd, 0);
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
    const std::string taken = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
    try {
        close(listen_tcp(taken));
        ADD_FAILURE() << "a second listener on " << taken;
    } catch (const std::system_error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot listen on " + taken), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(listen_tcp("no-such-host.invalid:2947"), std::system_error);
    close(fd);
}

}  // namespace
}  // namespace imud::ipc
