// imud's NMEA output with a known declination against Debian's real gpsd 3.22: gpsd reads the
// UDP stream (udp://127.0.0.1:PORT, as gpsd(8) documents) and turns HDT into ATT objects with
// heading = magnetic + declination, which gpspipe -w prints. The daemon does not know the
// declination yet, so this drives ipc::nmea::NmeaOutput directly (NmeaOptions::declination_deg).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ipc/nmea/nmea_output.hpp"

extern char** environ;

namespace imud::ipc::nmea {
namespace {

using namespace std::chrono_literals;

unsigned gpsd_test_free_port(int type) {
    const int fd = ::socket(AF_INET, type | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return 0;
    }
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    ::close(fd);
    return ntohs(a.sin_port);
}

std::string gpsd_test_which(const std::string& program) {
    for (const char* dir : {"/usr/sbin", "/usr/bin", "/sbin", "/bin"}) {
        const std::string p = std::string(dir) + "/" + program;
        if (::access(p.c_str(), X_OK) == 0) return p;
    }
    return "";
}

// A child process, killed and reaped at the end.
class GpsdTestChild {
public:
    GpsdTestChild(const std::vector<std::string>& argv, int stdout_fd) {
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&fa, stdout_fd, 1);
        posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", 0, 0);
        if (posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ) != 0) pid_ = -1;
        posix_spawn_file_actions_destroy(&fa);
    }
    ~GpsdTestChild() {
        if (pid_ > 0) {
            ::kill(pid_, SIGTERM);
            int st = 0;
            ::waitpid(pid_, &st, 0);
        }
    }
    GpsdTestChild(const GpsdTestChild&) = delete;
    GpsdTestChild& operator=(const GpsdTestChild&) = delete;
    bool running() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }

private:
    pid_t pid_ = -1;
};

bool gpsd_test_connects(unsigned port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    return ok;
}

TEST(NmeaGpsd, HdtWithAKnownDeclinationBecomesGpsdAtt) {
    const std::string gpsd = gpsd_test_which("gpsd"), gpspipe = gpsd_test_which("gpspipe");
    ASSERT_FALSE(gpsd.empty()) << "gpsd is missing: install Debian's gpsd (tools/install-deps.sh)";
    ASSERT_FALSE(gpspipe.empty())
        << "gpspipe is missing: install Debian's gpsd-clients (tools/install-deps.sh)";
    char tmpl[] = "/tmp/imud-nmea-gpsd-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const std::string dir = tmpl;
    const unsigned udp_port = gpsd_test_free_port(SOCK_DGRAM);
    const unsigned gpsd_port = gpsd_test_free_port(SOCK_STREAM);
    ASSERT_NE(udp_port * gpsd_port, 0u);
    GpsdTestChild daemon({gpsd, "-N", "-n", "-S", std::to_string(gpsd_port), "-F",
                          dir + "/gpsd.sock", "udp://127.0.0.1:" + std::to_string(udp_port)},
                         -1);
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (!gpsd_test_connects(gpsd_port)) {
        ASSERT_TRUE(daemon.running()) << "gpsd exited";
        ASSERT_LT(std::chrono::steady_clock::now(), end) << "gpsd did not listen";
        std::this_thread::sleep_for(20ms);
    }
    int pipe_fds[2];
    ASSERT_EQ(::pipe2(pipe_fds, O_CLOEXEC), 0);
    GpsdTestChild pipe({gpspipe, "-w", "127.0.0.1:" + std::to_string(gpsd_port)}, pipe_fds[1]);
    ::close(pipe_fds[1]);
    NmeaOptions o;
    o.udp.push_back(resolve("127.0.0.1:" + std::to_string(udp_port), false));
    o.kinds = kind_bit(Kind::hdt) | kind_bit(Kind::hdm) | kind_bit(Kind::xdr);
    o.declination_deg = 12.5;
    NmeaOutput out(o);
    out.start();
    std::atomic<bool> done{false};
    std::thread feeder([&] {  // 10 reports a second until the ATT is seen
        SampleReport r;
        r.device = "sim0";
        r.heading = r.mag_heading = 100.0 * 3.14159265358979323846 / 180;  // magnetic 100°
        r.heading_ref = imud::ipc::HeadingRef::magnetic;
        for (std::int64_t i = 0; !done; ++i) {
            r.t_ns = i * 100'000'000LL;
            out.publish(r, 10);
            std::this_thread::sleep_for(100ms);
        }
    });
    nlohmann::json att;
    std::string pending;
    const auto give_up = std::chrono::steady_clock::now() + 60s;
    while (!att.is_object() && std::chrono::steady_clock::now() < give_up) {
        pollfd p{pipe_fds[0], POLLIN, 0};
        if (::poll(&p, 1, 200) != 1) continue;
        char buf[4096];
        const ssize_t n = ::read(pipe_fds[0], buf, sizeof buf);
        if (n <= 0) break;  // gpspipe ended
        pending.append(buf, static_cast<std::size_t>(n));
        for (auto nl = pending.find('\n'); nl != std::string::npos; nl = pending.find('\n')) {
            auto j = nlohmann::json::parse(pending.substr(0, nl), nullptr, false);
            pending.erase(0, nl + 1);
            if (j.is_object() && j.value("class", "") == "ATT") att = j;
        }
    }
    done = true;
    feeder.join();
    out.stop();
    ::close(pipe_fds[0]);
    std::filesystem::remove_all(dir);
    ASSERT_TRUE(att.is_object()) << "no ATT from gpsd";
    EXPECT_EQ(att.value("device", ""), "udp://127.0.0.1:" + std::to_string(udp_port));
    EXPECT_NEAR(att.value("heading", -1.0), 112.5, 0.05);  // true = magnetic + declination
}

}  // namespace
}  // namespace imud::ipc::nmea
