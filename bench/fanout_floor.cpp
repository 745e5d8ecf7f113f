#include "bench/fanout_floor.hpp"

#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace imud::bench {
namespace {

constexpr std::size_t kLine = 300;  // about one raw IMU line of imud's protocol

std::int64_t mono_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

double cpu_seconds_self() {
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    auto s = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6;
    };
    return s(r.ru_utime) + s(r.ru_stime);
}

double percentile_us(const std::vector<std::int64_t>& sorted, double p) {
    if (sorted.empty()) return 0;
    const auto i = static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1));
    return static_cast<double>(sorted[i]) / 1000.0;
}

// The reader process: epolls every socket until `until_ns`, then writes its figures to `out`.
[[noreturn]] void read_all(const std::vector<int>& socks, std::int64_t until_ns, int out) {
    const int ep = epoll_create1(EPOLL_CLOEXEC);
    for (std::size_t i = 0; i < socks.size(); ++i) {
        epoll_event e{};
        e.events = EPOLLIN;
        e.data.u64 = i;
        epoll_ctl(ep, EPOLL_CTL_ADD, socks[i], &e);
    }
    std::vector<std::int64_t> lat;
    std::vector<std::string> partial(socks.size());
    std::array<epoll_event, 256> evs{};
    std::vector<char> buf(1 << 16);
    while (mono_ns() < until_ns) {
        const int k = epoll_wait(ep, evs.data(), static_cast<int>(evs.size()), 100);
        for (int j = 0; j < k; ++j) {
            const std::size_t i = evs[static_cast<std::size_t>(j)].data.u64;
            const ssize_t r = read(socks[i], buf.data(), buf.size());
            const std::int64_t now = mono_ns();
            if (r <= 0) continue;
            std::string& p = partial[i];
            p.append(buf.data(), static_cast<std::size_t>(r));
            std::size_t off = 0;
            for (; off + kLine <= p.size(); off += kLine) {
                std::int64_t sent = 0;
                std::memcpy(&sent, p.data() + off, sizeof sent);
                lat.push_back(now - sent);
            }
            p.erase(0, off);
        }
    }
    std::sort(lat.begin(), lat.end());
    const std::array<double, 4> res{percentile_us(lat, 0.5), percentile_us(lat, 0.99),
                                    percentile_us(lat, 0.999), static_cast<double>(lat.size())};
    (void)!write(out, res.data(), sizeof res);
    _exit(0);
}

// The publisher: a line to every socket at each tick from `t0_ns` to `end_ns`.
void publish_all(const std::vector<int>& socks, double rate_hz, std::int64_t t0_ns,
                 std::int64_t end_ns) {
    std::array<char, kLine> line{};
    line.fill('x');
    line.back() = '\n';
    const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
    for (std::int64_t t = t0_ns; t < end_ns; t += period) {
        const timespec ts{static_cast<time_t>(t / 1000000000), static_cast<long>(t % 1000000000)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
        for (int fd : socks) {
            const std::int64_t sent = mono_ns();
            std::memcpy(line.data(), &sent, sizeof sent);
            (void)!send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        }
    }
}

}  // namespace

FloorResult run_fanout_floor(int clients, double rate_hz, double seconds) {
    std::vector<int> pub, sub;
    for (int i = 0; i < clients; ++i) {
        int sv[2];
        if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) != 0)
            throw std::runtime_error("fanout floor: socketpair failed");
        pub.push_back(sv[0]);
        sub.push_back(sv[1]);
    }
    int res_pipe[2];
    if (pipe2(res_pipe, O_CLOEXEC) != 0) throw std::runtime_error("fanout floor: pipe failed");
    const std::int64_t t0 = mono_ns() + 500'000'000;
    const std::int64_t end = t0 + static_cast<std::int64_t>(seconds * 1e9);
    const pid_t child = fork();
    if (child < 0) throw std::runtime_error("fanout floor: fork failed");
    if (child == 0) {
        for (int fd : pub) close(fd);
        read_all(sub, end + 500'000'000, res_pipe[1]);
    }
    for (int fd : sub) close(fd);
    close(res_pipe[1]);
    const double cpu0 = cpu_seconds_self();
    publish_all(pub, rate_hz, t0, end);
    const double cpu = cpu_seconds_self() - cpu0;
    std::array<double, 4> res{};
    const bool got = read(res_pipe[0], res.data(), sizeof res) == sizeof res;
    close(res_pipe[0]);
    for (int fd : pub) close(fd);
    waitpid(child, nullptr, 0);
    if (!got) throw std::runtime_error("fanout floor: the reader gave no result");
    FloorResult r;
    r.p50_us = res[0];
    r.p99_us = res[1];
    r.p999_us = res[2];
    r.lines = static_cast<long long>(res[3]);
    r.publisher_cpu_percent = 100.0 * cpu / seconds;
    return r;
}

}  // namespace imud::bench
