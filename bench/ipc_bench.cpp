// ipc_bench: a real imud on sim: and N real socket clients; measures sample-to-client latency,
// loss for clients that keep reading, and the daemon's CPU and memory; then the floor of the
// same fan-out on this machine (bench/fanout_floor) and imud's ratio to it.
//   ipc_bench --clients N --rate HZ --seconds S [--batch-ms MS] [--no-floor] [--imud PATH]
// Prints one JSON object: p50_us, p99_us, p999_us, lost, received, cpu_percent, rss_kib,
// floor_p50_us, floor_p99_us, floor_cpu_percent, p99_ratio, cpu_ratio.
#include <signal.h>
#include <spawn.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench/fanout_floor.hpp"

extern char** environ;

namespace {

std::int64_t now_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// utime + stime of a process [clock ticks] and its resident set [KiB], from /proc.
std::pair<long long, long long> proc_usage(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string s((std::istreambuf_iterator<char>(stat)), {});
    std::istringstream rest(s.substr(s.rfind(')') + 2));
    std::string field;
    long long utime = 0, stime = 0;
    for (int i = 3; rest >> field; ++i) {
        if (i == 14) utime = std::stoll(field);
        if (i == 15) {
            stime = std::stoll(field);
            break;
        }
    }
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    long long rss = 0;
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmRSS:", 0) == 0) rss = std::stoll(line.substr(6));
    return {utime + stime, rss};
}

int connect_unix(const std::string& path) {
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    path.copy(a.sun_path, sizeof a.sun_path - 1);
    if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

struct Conn {
    int fd = -1;
    std::string buf;
    long long last_seq = -1;
    bool measuring = false;
};

// Pulls "key":<integer> out of a line without a full JSON parse (the bench must not be the
// bottleneck at 256 clients × 1 kHz).
bool int_field(std::string_view line, std::string_view key, long long& out) {
    auto p = line.find(key);
    if (p == std::string_view::npos) return false;
    p += key.size();
    auto r = std::from_chars(line.data() + p, line.data() + line.size(), out);
    return r.ec == std::errc();
}

struct Options {
    int clients = 1;
    double rate = 1000, seconds = 10, warmup = 2;
    double batch_ms = 1;  // the sim's batch: 1 = each sample on its own, as a data-ready chip
    bool floor = true;
    std::string imud = IMUD_BENCH_IMUD;
};

// What the clients saw over the measured time, and the daemon's CPU ticks and RSS.
struct Measurement {
    std::vector<std::int64_t> lat;                                // sample-to-client latency [ns]
    long long lost = 0, received = 0, overflows = 0, served = 0;  // served: clients with lines
    long long cpu_ticks = 0, rss_kib = 0;
};

// imud on sim: at the given rate, on a socket in `dir`; its pid, 0 when it did not start.
// Its config lifts the per-uid cap (64): every bench client is the same user.
pid_t spawn_imud(const Options& o, const std::string& dir, const std::string& sock) {
    const std::string config = dir + "/imud.conf";
    std::ofstream(config) << "max_clients_per_uid = 0\nmax_clients = 4096\n";
    const std::string uri = "sim:?rate=" + std::to_string(o.rate) +
                            "&batch_ms=" + std::to_string(o.batch_ms) + "&seed=1";
    std::vector<std::string> args{o.imud,     "--foreground", "--user",     "",
                                  "--config", config,         "--no-state", "--socket",
                                  sock,       "--device",     uri};
    std::vector<char*> argv_c;
    for (auto& a : args) argv_c.push_back(a.data());
    argv_c.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, o.imud.c_str(), nullptr, nullptr, argv_c.data(), environ) != 0) return 0;
    return pid;
}

// Connects every client, sends its WATCH and adds it to `ep`; false if one could not connect.
bool connect_watchers(const std::string& sock, std::vector<Conn>& conns, int ep) {
    for (int tries = 0; tries < 100 && connect_unix(sock) < 0; ++tries)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));  // imud starting: poll
    const std::string watch = "?WATCH={\"enable\":true,\"raw\":true,\"corrected\":false};\n";
    for (std::size_t i = 0; i < conns.size(); ++i) {
        conns[i].fd = connect_unix(sock);
        if (conns[i].fd < 0) {
            std::cerr << "ipc_bench: client " << i << " could not connect\n";
            return false;
        }
        (void)!write(conns[i].fd, watch.data(), watch.size());
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.u64 = i;
        epoll_ctl(ep, EPOLL_CTL_ADD, conns[i].fd, &ev);
    }
    return true;
}

// The complete lines of one client's buffer: latency and loss once measuring started.
void take_lines(Conn& c, std::int64_t t_recv, bool started, Measurement& m) {
    std::size_t pos = 0;
    for (std::size_t nl; (nl = c.buf.find('\n', pos)) != std::string::npos; pos = nl + 1) {
        std::string_view line(c.buf.data() + pos, nl - pos);
        if (line.find("\"class\":\"OVERFLOW\"") != std::string_view::npos) ++m.overflows;
        long long seq = 0, t_ns = 0;
        if (line.find("\"class\":\"IMU\"") == std::string_view::npos ||
            !int_field(line, "\"seq\":", seq) || !int_field(line, "\"t_ns\":", t_ns))
            continue;
        if (started) {
            if (c.measuring && seq > c.last_seq + 1) m.lost += seq - c.last_seq - 1;
            c.measuring = true;
            m.lat.push_back(t_recv - t_ns);
            ++m.received;
        }
        c.last_seq = seq;
    }
    c.buf.erase(0, pos);
}

// Reads every client until the warm-up and the measured time have passed.
Measurement measure(const Options& o, pid_t pid, std::vector<Conn>& conns, int ep) {
    Measurement m;
    m.lat.reserve(static_cast<std::size_t>(o.rate * o.seconds * o.clients) + 1024);
    const std::int64_t t_start = now_ns() + static_cast<std::int64_t>(o.warmup * 1e9);
    const std::int64_t t_end = t_start + static_cast<std::int64_t>(o.seconds * 1e9);
    long long cpu0 = 0;
    bool started = false;
    std::vector<epoll_event> evs(256);
    std::vector<char> chunk(1 << 16);
    while (now_ns() < t_end) {
        if (!started && now_ns() >= t_start) {
            cpu0 = proc_usage(pid).first;
            started = true;
        }
        const int n = epoll_wait(ep, evs.data(), static_cast<int>(evs.size()), 100);
        const std::int64_t t_recv = now_ns();
        for (int k = 0; k < n; ++k) {
            Conn& c = conns[evs[static_cast<std::size_t>(k)].data.u64];
            const ssize_t got = read(c.fd, chunk.data(), chunk.size());
            if (got <= 0) continue;
            c.buf.append(chunk.data(), static_cast<std::size_t>(got));
            take_lines(c, t_recv, started, m);
        }
    }
    for (const Conn& c : conns) m.served += c.measuring ? 1 : 0;
    const auto [cpu_end, rss_end] = proc_usage(pid);
    m.cpu_ticks = cpu_end - cpu0;
    m.rss_kib = rss_end;
    return m;
}

void print_report(const Options& o, Measurement& m, const imud::bench::FloorResult* floor) {
    std::sort(m.lat.begin(), m.lat.end());
    auto pct = [&](double p) {
        if (m.lat.empty()) return 0.0;
        auto i = static_cast<std::size_t>(p * static_cast<double>(m.lat.size() - 1));
        return static_cast<double>(m.lat[i]) / 1000.0;
    };
    const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
    nlohmann::json out = {
        {"clients", o.clients},
        {"rate_hz", o.rate},
        {"seconds", o.seconds},
        {"received", m.received},
        {"served", m.served},
        {"p50_us", pct(0.50)},
        {"p99_us", pct(0.99)},
        {"p999_us", pct(0.999)},
        {"lost", m.lost},
        {"overflows", m.overflows},
        {"cpu_percent", 100.0 * static_cast<double>(m.cpu_ticks) / ticks / o.seconds},
        {"rss_kib", m.rss_kib}};
    if (floor) {
        out["floor_p50_us"] = floor->p50_us;
        out["floor_p99_us"] = floor->p99_us;
        out["floor_cpu_percent"] = floor->publisher_cpu_percent;
        out["p99_ratio"] = out["p99_us"].get<double>() / floor->p99_us;
        out["cpu_ratio"] = out["cpu_percent"].get<double>() / floor->publisher_cpu_percent;
    }
    std::cout << out.dump() << "\n";
}

int run(int argc, char** argv) {
    Options o;
    CLI::App app{"ipc_bench: latency, loss, CPU and memory of a real imud serving N clients"};
    app.add_option("--clients", o.clients, "socket clients (0: the idle daemon's CPU and RSS)")
        ->check(CLI::Range(0, 4096));
    app.add_option("--rate", o.rate, "sim: sample rate [Hz]")->check(CLI::Range(1.0, 8000.0));
    app.add_option("--seconds", o.seconds, "measured time [s]")->check(CLI::Range(1.0, 3600.0));
    app.add_option("--warmup", o.warmup, "unmeasured start [s]");
    app.add_option("--batch-ms", o.batch_ms, "sim: batch_ms, its FIFO-like batch [ms]")
        ->check(CLI::Range(1.0, 1000.0));
    app.add_flag("--floor,!--no-floor", o.floor, "also measure the fan-out floor (default on)");
    app.add_option("--imud", o.imud, "imud binary");
    CLI11_PARSE(app, argc, argv);

    char dir_tmpl[] = "/tmp/ipc-bench-XXXXXX";
    const std::string dir = mkdtemp(dir_tmpl);
    const std::string sock = dir + "/imud.sock";
    const pid_t pid = spawn_imud(o, dir, sock);
    if (pid == 0) {
        std::cerr << "ipc_bench: cannot start " << o.imud << "\n";
        return 1;
    }
    std::vector<Conn> conns(static_cast<std::size_t>(o.clients));
    const int ep = epoll_create1(EPOLL_CLOEXEC);
    const bool connected = connect_watchers(sock, conns, ep);
    Measurement m;
    if (connected) m = measure(o, pid, conns, ep);
    kill(pid, SIGTERM);
    int st = 0;
    waitpid(pid, &st, 0);
    for (auto& c : conns) close(c.fd);
    close(ep);
    std::filesystem::remove_all(dir);
    if (!connected) return 1;
    if (m.served < o.clients)
        std::cerr << "ipc_bench: only " << m.served << " of " << o.clients << " clients got data\n";
    imud::bench::FloorResult floor;
    const bool with_floor = o.floor && o.clients > 0;  // no clients, no fan-out to compare
    if (with_floor) floor = imud::bench::run_fanout_floor(o.clients, o.rate, o.seconds);
    print_report(o, m, with_floor ? &floor : nullptr);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "ipc_bench: " << e.what() << "\n";
    } catch (...) {
        std::cerr << "ipc_bench: unknown exception\n";
    }
    return 1;
}
