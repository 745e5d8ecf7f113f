// Hostile clients (issue 10): running the server out of file descriptors, connect bursts,
// connections that never send a request, one uid taking every slot. After each attack the
// server must still answer ?DEVICES within a second.
#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "tests/ipc/test_support.hpp"

#ifndef IMUD_IPC_TEST_SERVER
#error "IMUD_IPC_TEST_SERVER must name the ipc_test_server binary"
#endif

namespace imud::ipc::test {
namespace {

using ServerHostile = ServerFixture;

bool any_contains(const std::vector<std::string>& lines, const std::string& fragment) {
    return std::any_of(lines.begin(), lines.end(),
                       [&](const std::string& l) { return l.find(fragment) != std::string::npos; });
}

// The daemon-level check of the issue: a fresh client gets ?DEVICES answered within 1 s.
void expect_devices_within_a_second(const std::string& path) {
    Client c(path);
    EXPECT_EQ(c.request("?DEVICES;", "DEVICES", 1000ms).at("class"), "DEVICES");
}

// The out-of-descriptors test and its helpers, down to the #endif. Not built with ASan/UBSan
// (IMUD_SANITIZE, which -fsanitize=address marks): their runtime needs descriptors of its own
// (UBSan's vptr check opens a pipe to probe memory) and aborts the server once they run out.
// The plain build runs it (tools/test.sh runs both); compiled out rather than skipped, so no
// run counts a skip as a pass.
#if !defined(__SANITIZE_ADDRESS__)
std::size_t count_containing(const std::string& text, const std::string& fragment) {
    std::size_t n = 0;
    for (auto at = text.find(fragment); at != std::string::npos; at = text.find(fragment, at + 1))
        ++n;
    return n;
}

// In a forked child: `fd` becomes `target`, kept across exec. dup2 onto itself would keep
// O_CLOEXEC (a runner that starts the test with fd 0 closed makes pipe2 return 0).
bool set_std_fd(int fd, int target) {
    if (fd == target) return fcntl(fd, F_SETFD, 0) == 0;
    return dup2(fd, target) == target;
}

// ipc_test_server in a child process whose RLIMIT_NOFILE is `nofile`, as `prlimit
// --nofile=64 ipc_test_server` would run it. Its stderr (the server's log) goes to a file.
class ChildServer {
public:
    ChildServer(const std::string& socket, const std::string& log_file, rlim_t nofile,
                std::vector<std::string> args) {
        args.insert(args.begin(), socket);
        args.insert(args.begin(), IMUD_IPC_TEST_SERVER);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        int in[2], out[2];
        if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0)
            throw std::runtime_error("pipe");
        const int err = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        pid_ = fork();
        if (pid_ == 0) {  // async-signal-safe calls only until exec
            const rlimit lim{nofile, nofile};
            // Exactly 0, 1, 2 open: descriptors inherited from the test runner (ctest leaks
            // its log file; CI runners more) would eat into the budget of `nofile`.
            if (!set_std_fd(in[0], 0) || !set_std_fd(out[1], 1) || !set_std_fd(err, 2) ||
                close_range(3, ~0U, 0) != 0 || setrlimit(RLIMIT_NOFILE, &lim) != 0) {
                _exit(126);
            }
            execv(argv[0], argv.data());
            _exit(127);
        }
        close(in[0]);
        close(out[1]);
        close(err);
        stdin_ = in[1];
        stdout_ = out[0];
    }
    ~ChildServer() { stop(); }
    ChildServer(const ChildServer&) = delete;
    ChildServer& operator=(const ChildServer&) = delete;

    /// Waits for its "ready" line.
    bool ready() {
        std::string got;
        pollfd p{stdout_, POLLIN, 0};
        while (got.find("ready\n") == std::string::npos && poll(&p, 1, 10000) == 1) {
            char buf[64];
            const ssize_t k = read(stdout_, buf, sizeof buf);
            if (k <= 0) return false;
            got.append(buf, static_cast<std::size_t>(k));
        }
        return got.find("ready\n") != std::string::npos;
    }

    /// User + system CPU time the child has used [s].
    double cpu_seconds() const {
        std::ifstream f("/proc/" + std::to_string(pid_) + "/stat");
        std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        std::istringstream rest(stat.substr(stat.rfind(')') + 2));  // fields from "state" on
        std::string field;
        double ticks = 0;
        for (int i = 3; i <= 15 && rest >> field; ++i) {
            if (i >= 14) ticks += std::stod(field);  // utime, stime
        }
        return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
    }

    /// Closes its stdin (it exits) and reaps it; its exit status, -1 if it had to be killed.
    int stop() {
        if (pid_ <= 0) return status_;
        close(stdin_);
        close(stdout_);
        int st = 0;
        if (!eventually([&] { return waitpid(pid_, &st, WNOHANG) == pid_; }, 10000ms)) {
            kill(pid_, SIGKILL);
            waitpid(pid_, &st, 0);
        }
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        pid_ = -1;
        return status_;
    }

private:
    pid_t pid_ = -1;
    int stdin_ = -1;
    int stdout_ = -1;
    int status_ = -1;
};

std::string file_text(const std::string& path) {
    std::ifstream f(path);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The attack: nofile=64, 100 clients. Old code: accept4 failed with EMFILE in a loop
// (a core at 100 %) and the excess clients hung without a word.
// On a failed assertion or an exception, prints what the server logged: its side of it.
class LogOnFailure {
public:
    explicit LogOnFailure(std::string path) : path_(std::move(path)) {}
    ~LogOnFailure() {
        if (std::uncaught_exceptions() > 0 || ::testing::Test::HasFailure())
            std::cerr << "server log " << path_ << ":\n" << file_text(path_) << "(end of log)\n";
    }
    LogOnFailure(const LogOnFailure&) = delete;
    LogOnFailure& operator=(const LogOnFailure&) = delete;

private:
    std::string path_;
};

TEST(ServerOutOfFds, ExcessClientsAreToldWhyAndTheServerDoesNotSpin) {
    TempDir dir;
    const std::string path = dir.file("imud.sock");
    const std::string log = dir.file("server.log");
    const LogOnFailure show_log(log);
    ChildServer child(path, log, 64, {"--max-clients-per-uid=0"});
    ASSERT_TRUE(child.ready());

    std::vector<std::unique_ptr<Client>> in;
    int refused = 0;
    int hung = 0;
    const double cpu0 = child.cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 100 && hung == 0; ++i) {
        auto c = std::make_unique<Client>(path);
        const auto j = c->read(2000ms);  // the CPU spent meanwhile is measured below
        if (!j) {
            ++hung;
            ADD_FAILURE() << "client " << i << " got neither VERSION nor ERROR";
            break;
        }
        if (j->value("class", "") == "VERSION") {
            in.push_back(std::move(c));
            continue;
        }
        ++refused;
        EXPECT_EQ(j->value("class", ""), "ERROR");
        EXPECT_NE(j->value("message", "").find("out of file descriptors"), std::string::npos)
            << j->dump();
        EXPECT_THROW(c->read(2000ms), ConnectionClosed);
    }
    const double cpu = child.cpu_seconds() - cpu0;
    const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - t0;
    // Refusing ~40 clients costs the server a few ms; a spinning accept loop burns the wall time.
    EXPECT_LT(cpu, 0.2 + 0.05 * wall.count())
        << "server CPU " << cpu << " s in " << wall.count() << " s";
    ASSERT_EQ(hung, 0);
    EXPECT_GE(in.size(), 20u);
    EXPECT_GE(refused, 30);
    EXPECT_EQ(in.size() + static_cast<std::size_t>(refused), 100u);

    // Still full: the clients in are served.
    EXPECT_EQ(in.front()->request("?DEVICES;", "DEVICES", 1000ms).at("class"), "DEVICES");

    // Some leave; once the server has seen it (a round trip after their close), newcomers get in.
    in.resize(in.size() - 10);
    in.front()->request("?VERSION;", "VERSION");
    auto again = std::make_unique<Client>(path);
    const auto v = again->read(2000ms);
    ASSERT_TRUE(v);
    EXPECT_EQ(v->value("class", ""), "VERSION");
    expect_devices_within_a_second(path);

    in.clear();
    again.reset();
    EXPECT_EQ(child.stop(), 0);
    const std::string text = file_text(log);
    EXPECT_EQ(count_containing(text, "out of file descriptors"), 1u) << "once, not per client:\n"
                                                                     << text;
    EXPECT_NE(text.find("accepting clients again (" + std::to_string(refused) + " refused"),
              std::string::npos)
        << text;
}
#endif  // !__SANITIZE_ADDRESS__

// Old code: listen(fd, 128), and the 129th of a burst of non-blocking connects got EAGAIN.
TEST_F(ServerHostile, ABurstOf1000ConnectsIsQueuedNotRefused) {
    constexpr int kBurst = 1000;
    int somaxconn = 0;
    std::ifstream("/proc/sys/net/core/somaxconn") >> somaxconn;
    if (somaxconn < kBurst) GTEST_SKIP() << "net.core.somaxconn is " << somaxconn;
    rlimit lim{};
    getrlimit(RLIMIT_NOFILE, &lim);
    if (lim.rlim_max < 2 * kBurst + 100) GTEST_SKIP() << "RLIMIT_NOFILE hard limit too low";
    lim.rlim_cur = lim.rlim_max;  // both ends of 1000 connections live in this process
    ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &lim), 0);

    ServerOptions opt;
    opt.path = path;
    opt.max_clients = 2 * kBurst;
    opt.max_clients_per_uid = 0;
    server = std::make_unique<Server>(opt, handler);  // listening, but nobody accepts yet
    const sockaddr_un addr = [&] {
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        std::memcpy(a.sun_path, path.data(), path.size());
        return a;
    }();
    std::vector<int> fds;
    int eagain = 0, other = 0;
    for (int i = 0; i < kBurst; ++i) {
        const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        ASSERT_GE(fd, 0);
        fds.push_back(fd);
        if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
            ++(errno == EAGAIN ? eagain : other);
        }
    }
    EXPECT_EQ(eagain, 0) << "the listen backlog is too short";
    EXPECT_EQ(other, 0);

    server->start();
    EXPECT_TRUE(eventually([&] { return counter("accepted") == kBurst; }, 10000ms))
        << counter("accepted") << " accepted";
    expect_devices_within_a_second(path);
    for (int fd : fds) close(fd);
}

// Old code kept a connection that never sent a request forever (1000 held 46 MB).
TEST_F(ServerHostile, ClientsWithoutARequestAreClosedAfterTheFirstRequestTimeout) {
    ServerOptions opt;
    opt.first_request_timeout_s = 0.3;
    start(opt);
    auto watching = watcher();  // sent ?WATCH
    auto asked = connect();
    asked->request("?VERSION;", "VERSION");
    const auto t0 = std::chrono::steady_clock::now();
    auto idle = connect();
    auto garbage = connect();  // a line that does not parse is not a request
    garbage->send("hello");
    EXPECT_EQ(garbage->read(3000ms).value_or(nlohmann::json{}).value("class", ""), "ERROR");
    auto partial = connect();  // a request line never finished
    ASSERT_EQ(::send(partial->fd(), "?WATCH={", 8, MSG_NOSIGNAL), 8);

    for (Client* c : {idle.get(), garbage.get(), partial.get()}) {
        const auto errors = read_until_closed(*c);
        ASSERT_FALSE(errors.empty());
        EXPECT_EQ(errors.back(), "<closed>");
        EXPECT_TRUE(any_contains(errors, "no request within 0.3 s of connecting"))
            << errors.front();
    }
    EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms) << "closed before the timeout";
    EXPECT_EQ(counter("disconnected_idle"), 3u);

    // Their deadlines passed too, but they spoke the protocol.
    EXPECT_EQ(watching->request("?VERSION;", "VERSION").at("class"), "VERSION");
    EXPECT_EQ(asked->request("?VERSION;", "VERSION").at("class"), "VERSION");
    expect_devices_within_a_second(path);
}

// A child with uid 65534 that connects when told to; exits 0 if greeted with VERSION. Forked
// before the server starts (forking a process that runs threads is unsafe).
class OtherUidClient {
public:
    explicit OtherUidClient(const std::string& path) {
        int fds[2];
        if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
        pid_ = fork();
        if (pid_ == 0) {
            close(fds[1]);
            alarm(30);
            const gid_t groups[] = {65534};
            if (setgroups(1, groups) != 0 || setresgid(65534, 65534, 65534) != 0 ||
                setresuid(65534, 65534, 65534) != 0) {
                _exit(10);
            }
            char go = 0;
            if (read(fds[0], &go, 1) != 1) _exit(11);
            try {
                Client c(path);
                const auto j = c.read(3000ms);
                _exit(j && j->value("class", "") == "VERSION" ? 0 : 12);
            } catch (...) {
                _exit(13);
            }
        }
        close(fds[0]);
        go_fd_ = fds[1];
    }
    ~OtherUidClient() {
        if (go_fd_ >= 0) close(go_fd_);
        if (pid_ > 0) waitpid(pid_, nullptr, 0);
    }
    OtherUidClient(const OtherUidClient&) = delete;
    OtherUidClient& operator=(const OtherUidClient&) = delete;

    /// Lets it connect; its exit status (-1 if it did not exit normally).
    int go() {
        const char byte = 1;
        if (write(go_fd_, &byte, 1) != 1) return -1;
        int st = 0;
        const bool reaped = waitpid(pid_, &st, 0) == pid_;
        pid_ = -1;
        return reaped && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }

private:
    pid_t pid_ = -1;
    int go_fd_ = -1;
};

// Old code let one uid take every slot (and the 1000 idle connections above).
TEST_F(ServerHostile, ConnectionsPerUidAreCappedBelowTheGlobalCap) {
    std::unique_ptr<OtherUidClient> other;
    if (geteuid() == 0) other = std::make_unique<OtherUidClient>(path);
    // Shared with the server's log callback: the server (a fixture member) outlives this
    // body and may still log while it stops; a local mutex would be gone by then.
    struct Log {
        std::mutex mu;
        std::vector<std::string> lines;
    };
    const auto server_log = std::make_shared<Log>();
    ServerOptions opt;
    opt.mode = 0666;
    opt.max_clients = 10;
    opt.max_clients_per_uid = 3;
    opt.log = [server_log](const std::string& line) {
        std::lock_guard lk(server_log->mu);
        server_log->lines.push_back(line);
    };
    start(opt);
    std::vector<std::unique_ptr<Client>> mine;
    for (int i = 0; i < 3; ++i) mine.push_back(connect());
    const std::string refusal =
        "too many connections from uid " + std::to_string(geteuid()) + " (at most 3)";
    for (int i = 0; i < 4; ++i) {
        Client extra(path);
        const auto errors = read_until_closed(extra);
        EXPECT_EQ(errors, (std::vector<std::string>{refusal, "<closed>"}));
    }
    EXPECT_EQ(counter("rejected_uid"), 4u);
    EXPECT_EQ(counter("clients"), 3u);
    if (other) {
        EXPECT_EQ(other->go(), 0) << "another uid still gets in";
    }
    {
        std::lock_guard lk(server_log->mu);
        const auto& log = server_log->lines;
        EXPECT_EQ(std::count_if(
                      log.begin(), log.end(),
                      [&](const std::string& l) { return l.find(refusal) != std::string::npos; }),
                  1)
            << "logged once, not per refusal";
    }

    mine.pop_back();  // one leaves: there is room again
    ASSERT_TRUE(eventually([&] { return counter("clients") == 2; }));
    mine.push_back(connect());
    EXPECT_EQ(mine.back()->request("?DEVICES;", "DEVICES", 1000ms).at("class"), "DEVICES");
}

TEST_F(ServerHostile, TheGlobalCapStillAppliesBelowThePerUidOne) {
    ServerOptions opt;
    opt.max_clients = 2;
    opt.max_clients_per_uid = 5;
    start(opt);
    auto a = connect();
    auto b = connect();
    Client third(path);
    const auto errors = read_until_closed(third);
    EXPECT_EQ(errors, (std::vector<std::string>{"too many clients (at most 2)", "<closed>"}));
    EXPECT_EQ(counter("rejected_full"), 1u);
    EXPECT_EQ(counter("rejected_uid"), 0u);
}

TEST(ServerOptionsDefaults, HostileClientsAreBoundedByDefault) {
    const ServerOptions o;
    EXPECT_GT(o.max_clients_per_uid, 0u);
    EXPECT_LT(o.max_clients_per_uid, o.max_clients);
    EXPECT_GT(o.first_request_timeout_s, 0.0);
    EXPECT_GT(o.max_garbage_bytes, 0u) << "an endless line without a newline is bounded";
}

}  // namespace
}  // namespace imud::ipc::test
