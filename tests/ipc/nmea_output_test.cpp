// The NMEA output over real loopback sockets: UDP datagrams at the configured rate, heading
// sentences only while referenced, the device choice, and the TCP listener's limits (a slow
// client is dropped while another loses nothing, a client cap, input discarded up to a limit).
#include "ipc/nmea/nmea_output.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace imud::ipc::nmea {
namespace {

using namespace std::chrono_literals;

struct Fd {
    int fd = -1;
    explicit Fd(int f) : fd(f) {}
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
};

unsigned port_of(int fd) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
}

int udp_receiver() {
    int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    return fd;
}

unsigned free_tcp_port() {
    Fd s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(s.fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    return port_of(s.fd);
}

int tcp_connect(unsigned port, int rcvbuf = 0) {
    int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (rcvbuf > 0) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    return fd;
}

// Datagrams until `timeout` passes without one.
std::vector<std::string> receive_all(int fd, std::chrono::milliseconds quiet) {
    std::vector<std::string> out;
    char buf[512];
    pollfd p{fd, POLLIN, 0};
    while (::poll(&p, 1, static_cast<int>(quiet.count())) == 1) {
        const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
        if (n <= 0) break;
        out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
}

// Exactly the next `n` datagrams, waiting up to 20 s for them (a loaded machine only waits longer).
std::vector<std::string> receive_n(int fd, std::size_t n) {
    std::vector<std::string> out;
    char buf[512];
    pollfd p{fd, POLLIN, 0};
    while (out.size() < n && ::poll(&p, 1, 20000) == 1) {
        const ssize_t got = ::recv(fd, buf, sizeof buf, 0);
        if (got <= 0) break;
        out.emplace_back(buf, static_cast<std::size_t>(got));
    }
    return out;
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::seconds limit = 20s) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
        if (pred()) return true;
        std::this_thread::sleep_for(5ms);
    }
    return pred();
}

SampleReport sample(const std::string& device, std::int64_t t_ns, bool referenced) {
    SampleReport r;
    r.device = device;
    r.t_ns = t_ns;
    r.heading = r.mag_heading = 1.0;  // 57.3°
    r.heading_ref = referenced ? imud::ipc::HeadingRef::magnetic : imud::ipc::HeadingRef::none;
    r.gyro_corrected = {0, 0, -0.01};  // turning to starboard
    return r;
}

NmeaOptions all_kinds() {
    NmeaOptions o;
    for (Kind k : kAllKinds) o.kinds |= kind_bit(k);
    return o;
}

TEST(NmeaOutput, UdpAtTheConfiguredRate) {
    Fd rx(udp_receiver());
    NmeaOptions o = all_kinds();
    o.udp.push_back(resolve("127.0.0.1:" + std::to_string(port_of(rx.fd)), false));
    o.rate_hz = 10;
    NmeaOutput out(o);
    out.start();
    for (int i = 0; i < 100; ++i) out.publish(sample("sim0", i * 10'000'000LL, true), 100);
    auto got = receive_n(rx.fd, 40);
    EXPECT_TRUE(receive_all(rx.fd, 300ms).empty());  // and no more
    out.stop();
    ASSERT_EQ(got.size(), 40u);  // 1 s at 10 Hz, 4 sentences each (no HDT: no declination)
    EXPECT_EQ(got[0], finish("HCHDG,57.3,,,,"));
    EXPECT_EQ(got[1], finish("HCHDM,57.3,M"));
    EXPECT_EQ(got[2], finish("HCROT,34.4,A"));  // 0.01 rad/s = 34.4°/min, to starboard
    EXPECT_EQ(got[3], finish("HCXDR,A,0.0,D,PTCH,A,0.0,D,ROLL"));
    const auto st = out.stats();
    EXPECT_EQ(st.at("sentences_sent"), 40u);
    EXPECT_EQ(st.at("dropped"), 0u);
    EXPECT_EQ(st.at("sent_bytes"), [&] {
        std::size_t n = 0;
        for (const auto& s : got) n += s.size();
        return n;
    }());
    EXPECT_EQ(out.target(), o.udp[0].text.insert(0, "udp "));
}

TEST(NmeaOutput, NoHeadingWhileUnreferenced) {
    Fd rx(udp_receiver());
    NmeaOptions o = all_kinds();
    o.udp.push_back(resolve("127.0.0.1:" + std::to_string(port_of(rx.fd)), false));
    NmeaOutput out(o);
    out.start();
    for (int i = 0; i < 20; ++i) out.publish(sample("sim0", i * 10'000'000LL, false), 100);
    auto got = receive_n(rx.fd, 4);
    EXPECT_TRUE(receive_all(rx.fd, 300ms).empty());
    out.stop();
    ASSERT_EQ(got.size(), 4u);  // 2 reports: ROT and XDR
    for (const auto& s : got) EXPECT_TRUE(s.starts_with("$HCROT") || s.starts_with("$HCXDR")) << s;
    EXPECT_EQ(out.stats().at("heading_omitted"), 2u);
}

TEST(NmeaOutput, NamedDeviceOnlyAndMissingDeviceIsCounted) {
    Fd rx(udp_receiver());
    NmeaOptions o = all_kinds();
    o.udp.push_back(resolve("127.0.0.1:" + std::to_string(port_of(rx.fd)), false));
    o.kinds = kind_bit(Kind::hdm);
    o.device = "b";
    NmeaOutput out(o);
    out.start();
    for (int i = 0; i < 10; ++i) out.publish(sample("a", i * 100'000'000LL, true), 10);
    EXPECT_TRUE(receive_all(rx.fd, 200ms).empty());
    EXPECT_EQ(out.stats().at("samples_ignored"), 10u);
    EXPECT_NE(out.last_error().find("device 'b' is not publishing"), std::string::npos);
    out.publish(sample("b", 0, true), 10);
    EXPECT_EQ(receive_n(rx.fd, 1).size(), 1u);
    EXPECT_EQ(out.last_error(), "");
    out.stop();
}

TEST(NmeaOutput, DefaultDeviceIsTheFirstUntilItFallsSilent) {
    Fd rx(udp_receiver());
    NmeaOptions o = all_kinds();
    o.udp.push_back(resolve("127.0.0.1:" + std::to_string(port_of(rx.fd)), false));
    o.kinds = kind_bit(Kind::hdm);
    NmeaOutput out(o);
    out.start();
    out.publish(sample("a", 0, true), 10);
    EXPECT_EQ(receive_n(rx.fd, 1).size(), 1u);
    SampleReport other = sample("b", 1'000'000'000, true);
    other.heading = other.mag_heading = 2.0;
    out.publish(other, 10);  // "a" still publishing: ignored
    EXPECT_EQ(out.stats().at("samples_ignored"), 1u);
    out.publish(sample("a", 1'500'000'000, true), 10);
    EXPECT_EQ(receive_n(rx.fd, 1), std::vector<std::string>{finish("HCHDM,57.3,M")});
    other.t_ns = 3'600'000'000;  // "a" silent for 2.1 s: "b" takes over
    out.publish(other, 10);
    EXPECT_EQ(receive_n(rx.fd, 1), std::vector<std::string>{finish("HCHDM,114.6,M")});
    out.stop();
}

TEST(NmeaOutput, SlowTcpClientIsDroppedOthersLoseNothing) {
    NmeaOptions o = all_kinds();
    const unsigned port = free_tcp_port();
    o.tcp = resolve("127.0.0.1:" + std::to_string(port), true);
    o.tcp_client_buffer = 4096;
    o.queue_capacity = 1 << 20;
    NmeaOutput out(o);
    out.start();
    Fd fast(tcp_connect(port));
    Fd slow(tcp_connect(port, 4096));  // never reads
    ASSERT_TRUE(wait_for([&] { return out.stats().at("tcp_clients") == 2; }));
    std::atomic<std::size_t> got{0};
    std::atomic<bool> done{false};
    std::thread reader([&] {
        char buf[65536];
        while (!done) {
            pollfd p{fast.fd, POLLIN, 0};
            if (::poll(&p, 1, 50) == 1) {
                const ssize_t n = ::recv(fast.fd, buf, sizeof buf, 0);
                if (n <= 0) break;
                got += static_cast<std::size_t>(n);
            }
        }
    });
    const int reports = 40000;  // ~5 MB: far more than the slow client's socket buffers hold
    for (int i = 0; i < reports; ++i) {
        out.publish(sample("sim0", i * 100'000'000LL, true), 10);
        if (i % 1000 == 999) {  // pace to the I/O thread, so that the queue never overflows
            ASSERT_TRUE(
                wait_for([&] { return out.stats().at("sentences_sent") >= 4u * (i - 999); }));
        }
    }
    const std::size_t expected = [&] {
        Report r;
        r.heading_mag_deg = 57.29577951308232;
        r.pitch_deg = r.roll_deg = 0;
        r.rot_deg_min = 0.01 * 57.29577951308232 * 60;
        std::size_t n = 0;
        for (const auto& s : encode(r, o.kinds, "HC")) n += s.size();
        return n * reports;
    }();
    EXPECT_TRUE(wait_for([&] { return got == expected; }, 60s)) << got << " of " << expected;
    done = true;
    reader.join();
    const auto st = out.stats();
    EXPECT_EQ(st.at("tcp_clients_dropped"), 1u);
    EXPECT_EQ(st.at("tcp_clients"), 1u);
    EXPECT_EQ(st.at("dropped"), 0u);
    out.stop();
}

TEST(NmeaOutput, TcpClientCapAndInputLimit) {
    NmeaOptions o = all_kinds();
    const unsigned port = free_tcp_port();
    o.tcp = resolve("127.0.0.1:" + std::to_string(port), true);
    o.max_tcp_clients = 1;
    o.tcp_input_limit = 1000;
    NmeaOutput out(o);
    out.start();
    Fd first(tcp_connect(port));
    ASSERT_TRUE(wait_for([&] { return out.stats().at("tcp_clients") == 1; }));
    Fd second(tcp_connect(port));
    char c;
    pollfd p{second.fd, POLLIN, 0};
    ASSERT_EQ(::poll(&p, 1, 10000), 1);
    EXPECT_EQ(::recv(second.fd, &c, 1, 0), 0);  // closed at once
    EXPECT_TRUE(wait_for([&] { return out.stats().at("tcp_clients_refused") == 1; }));
    // Some input is read and ignored; past the limit the client is let go.
    const std::string talk(600, 'x');
    ASSERT_EQ(::send(first.fd, talk.data(), talk.size(), MSG_NOSIGNAL), 600);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(out.stats().at("tcp_clients"), 1u);
    ASSERT_EQ(::send(first.fd, talk.data(), talk.size(), MSG_NOSIGNAL), 600);
    EXPECT_TRUE(wait_for([&] { return out.stats().at("tcp_clients") == 0; }));
    EXPECT_EQ(out.stats().at("tcp_clients_dropped"), 1u);
    out.stop();
}

TEST(NmeaOutput, AddressesParseAndResolve) {
    EXPECT_EQ(parse_host_port("127.0.0.1:10110").port, 10110u);
    EXPECT_EQ(parse_host_port("[::1]:5").host, "::1");
    EXPECT_EQ(parse_host_port("localhost:1").host, "localhost");
    for (const char* bad : {"", "host", ":1", "h:0", "h:65536", "h:x", "::1:5", "[::1]5", "[::1"})
        EXPECT_THROW(parse_host_port(bad), std::invalid_argument) << bad;
    EXPECT_EQ(resolve("[::1]:10110", false).addr.ss_family, AF_INET6);
    EXPECT_EQ(resolve("localhost:10110", false).len > 0, true);
    EXPECT_THROW(resolve("no-such-host.invalid:10110", false), std::runtime_error);
}

TEST(NmeaOutput, TcpAddressInUseFailsStart) {
    Fd s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(s.fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ASSERT_EQ(::listen(s.fd, 1), 0);
    NmeaOptions o = all_kinds();
    o.tcp = resolve("127.0.0.1:" + std::to_string(port_of(s.fd)), true);
    NmeaOutput out(o);
    EXPECT_THROW(out.start(), std::system_error);
    out.stop();  // harmless when never started
}

}  // namespace
}  // namespace imud::ipc::nmea
