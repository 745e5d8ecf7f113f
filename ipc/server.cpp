// Unix-socket server: one epoll thread for accept/requests/flushing; publish() writes from the
// caller's thread. Locking: a shared_mutex over the client list (publish takes it shared, the
// server thread exclusively only to add or remove a client) and one mutex per client guarding
// its output buffer, WATCH spec and overflow state. A client's fd is closed under its mutex,
// so a publisher holding that mutex never writes to a reused descriptor.
#include "ipc/server.hpp"

#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <list>
#include <map>
#include <mutex>
#include <shared_mutex>
#include <sstream>
#include <system_error>
#include <thread>
#include <unordered_map>

#include "ipc/peer.hpp"
#include "ipc/socket_file.hpp"
#include "ipc/sys_error.hpp"
#include "ipc/watch.hpp"

namespace imud::ipc {
namespace {

constexpr gid_t kNoGroup = static_cast<gid_t>(-1);
constexpr std::size_t kReadChunk = 4096;
// Accepts per readiness event: a connect flood cannot starve the clients already in.
constexpr int kAcceptBatch = 64;
// A paused listener (accept failing for want of fds or memory) is retried this often even
// when no client leaves.
constexpr auto kListenerRetry = std::chrono::seconds(1);

using Clock = std::chrono::steady_clock;

// Best effort, without waiting: a client we refuse gets one ERROR line, then the close.
void refuse(int fd, const std::string& error_line) {
    (void)send(fd, error_line.data(), error_line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    close(fd);
}

// Wakes the server thread. A failure (EAGAIN: the counter is full) means it is awake already.
void wake(int eventfd) { eventfd_write(eventfd, 1); }

// The end of the next request in `in` from `start`: a newline or, with `semicolon`, also a ';'
// outside a JSON string (gpsd's clients send "?WATCH={...};" with no newline after it).
std::size_t request_end(const std::string& in, std::size_t start, bool semicolon) {
    if (!semicolon) return in.find('\n', start);
    bool in_string = false, escaped = false;
    for (std::size_t i = start; i < in.size(); ++i) {
        const char ch = in[i];
        if (ch == '\n') return i;
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (ch == '\\')
                escaped = true;
            else if (ch == '"')
                in_string = false;
        } else if (ch == '"') {
            in_string = true;
        } else if (ch == ';') {
            return i;
        }
    }
    return std::string::npos;
}

// The spare descriptor of the reserve-fd trick (see Impl::refuse_for_want_of_fds).
int open_reserve() { return open("/dev/null", O_RDONLY | O_CLOEXEC); }

std::string seconds_text(double s) {
    std::ostringstream o;
    o << s;
    return o.str();
}

}  // namespace

// Named, not anonymous: Server::Impl (a type with linkage) holds these.
namespace detail {

struct Conn {
    int fd = -1;  // closed (and set to -1) under mu
    Peer peer;

    std::mutex mu;
    std::string out;  // pending output; bytes before out_off are sent
    std::size_t out_off = 0;
    WatchSpec spec;
    std::map<std::string, std::uint64_t> lost;  // samples dropped per device since OVERFLOW
    bool overflowing = false;                   // dropping samples until the buffer drains to half
    bool dead = false;                          // closed or broken: queue nothing more
    bool flush_queued = false;                  // in Impl::to_flush (handed to the server thread)
    bool held = false;  // in Impl::held: its WATCH batch_ms is running before the write

    // Server thread only.
    std::string in;           // received bytes not yet forming a line
    bool discarding = false;  // skipping the rest of an over-long line
    std::size_t discarded = 0;
    std::size_t bad_streak = 0;
    bool input_paused = false;      // output backlog too large: stop reading requests
    bool awaiting_reply = false;    // a handle_later request is open: the next ones wait
    bool awaiting_request = false;  // no parsed request yet: in Impl::awaiting
    Clock::time_point request_deadline;
    std::list<std::shared_ptr<Conn>>::iterator awaiting_pos;

    std::size_t pending() const { return out.size() - out_off; }
};

}  // namespace detail
using detail::Conn;

struct Server::Impl {
    ServerOptions opt;
    Handler& handler;
    const Dialect& dialect;  // opt.dialect, or the imud protocol's
    int listen_fd = -1;
    int epoll_fd = -1;
    int wake_fd = -1;
    bool created_path = false;
    bool stopped = false;
    std::atomic<bool> stopping{false};
    std::thread thread;
    std::string denied_suffix;  // " needs root or group imud"

    mutable std::shared_mutex clients_mu;
    std::vector<std::shared_ptr<Conn>> clients;            // publish iterates this
    std::unordered_map<int, std::shared_ptr<Conn>> by_fd;  // server thread only
    std::vector<std::shared_ptr<Conn>> graveyard;          // freed after each epoll batch
    std::atomic<std::size_t> watching{0};

    // Admission (server thread only). A refusal episode is logged when it starts and ends.
    struct Episode {
        bool on = false;
        std::uint64_t refused = 0;
    };
    struct UidSlots {
        std::size_t clients = 0;
        Episode full;
    };
    int reserve_fd = -1;           // spare fd, given up to refuse a client on EMFILE
    bool listener_paused = false;  // listen_fd polled for nothing
    Clock::time_point listener_retry;
    Episode no_fds, full;
    std::unordered_map<uid_t, UidSlots> per_uid;
    std::list<std::shared_ptr<Conn>> awaiting;  // no request yet, oldest (first deadline) first

    // Clients with fresh output for the server thread to write.
    std::mutex flush_mu;
    std::vector<std::shared_ptr<Conn>> to_flush;
    // The publishing thread's own (begin_batch .. end_batch): clients whose buffer was empty
    // when the batch's first line for them was queued; end_batch writes each once.
    bool batching = false;
    std::vector<std::shared_ptr<Conn>> batch_written;
    // Under flush_mu: clients holding lines for their WATCH batch_ms, by write deadline, and
    // when the server thread will next wake by itself (a hold due earlier must wake it).
    std::multimap<Clock::time_point, std::weak_ptr<Conn>> held;
    Clock::time_point planned_wake = Clock::time_point::max();
    // Clients whose handle_later reply was sent: the server thread reads on (same eventfd).
    std::vector<std::weak_ptr<Conn>> resumed;

    struct Counters {
        std::atomic<std::uint64_t> accepted{0}, rejected_full{0}, requests{0}, bad_requests{0},
            denied{0}, samples_published{0}, lines_encoded{0}, lines_sent{0}, samples_dropped{0},
            disconnected_flood{0}, disconnected_slow{0}, disconnected_error{0}, rejected_uid{0},
            rejected_fd{0}, disconnected_idle{0}, sends{0};
    } n;

    Impl(ServerOptions o, Handler& h)
        : opt(std::move(o)), handler(h), dialect(opt.dialect ? *opt.dialect : imud_dialect()) {}

    void open_socket();
    void loop();
    int wait_timeout_ms();
    void on_timeouts();
    // A client whose WATCH has batch_ms starts holding lines; true when the server thread
    // must be woken to honour its deadline.
    bool hold(const std::shared_ptr<Conn>& cp);
    void write_held(Clock::time_point now);
    void accept_all();
    bool refuse_for_want_of_fds();
    void pause_listener(int err);
    void resume_listener();
    void admit(int fd);
    void add_client(int fd, const Peer& peer);
    void start_episode(Episode& e, const std::string& message);
    void end_episode(Episode& e, const std::string& what);
    void warn(const std::string& message) const;
    void got_request(Conn& c);
    void free_slot(uid_t uid);
    bool compute_privileged(const Peer& p) const;
    void on_readable(Conn& c);
    void feed(Conn& c, const char* data, std::size_t len);
    bool process_buffered(Conn& c);
    void process_line(Conn& c, std::string_view line);
    bool ask_later(Conn& c, const Request& r);
    void resume_answered();
    void reply(Conn& c, const std::string& lines);
    void bad_request(Conn& c, const std::string& message);
    void on_writable(Conn& c);
    void close_conn(Conn& c, std::atomic<std::uint64_t>* reason, const std::string& farewell = {});
    void close_all();
    void flush_queued();
    // A client with new lines and no write pending: write now (up to `direct_left` clients)
    // or hand it to the server thread; true when it was handed over (wake the thread).
    bool start_write(const std::shared_ptr<Conn>& cp, std::size_t& direct_left);

    // Under c.mu.
    void flush_locked(Conn& c);
    void set_spec_locked(Conn& c, const WatchSpec& w);
};

// ---- socket setup ------------------------------------------------------------------------

void Server::Impl::open_socket() {
    if (opt.listen_fd >= 0) {  // socket activation: systemd owns the path
        listen_fd = opt.listen_fd;
        const int flags = fcntl(listen_fd, F_GETFL);
        if (flags < 0 || fcntl(listen_fd, F_SETFL, flags | O_NONBLOCK) < 0) {
            throw sys_error(errno, "cannot use inherited socket for " + opt.path);
        }
        return;
    }
    listen_fd = create_listening_socket(opt.path, opt.mode, opt.group);
    created_path = true;
}

bool Server::Impl::compute_privileged(const Peer& p) const {
    if (p.uid == 0 || p.uid == geteuid()) return true;
    return opt.privileged_group != kNoGroup && user_in_group(p.uid, p.gid, opt.privileged_group);
}

// ---- event loop --------------------------------------------------------------------------

void Server::Impl::loop() {
    std::array<epoll_event, 64> events{};
    while (!stopping.load()) {
        const int k =
            epoll_wait(epoll_fd, events.data(), static_cast<int>(events.size()), wait_timeout_ms());
        if (k < 0) {
            if (errno == EINTR) continue;
            break;  // cannot happen with valid fds; leaving the loop beats spinning
        }
        for (int i = 0; i < k; ++i) {
            const int fd = events[static_cast<std::size_t>(i)].data.fd;
            const std::uint32_t ev = events[static_cast<std::size_t>(i)].events;
            if (fd == wake_fd) {  // stop() or queued output; stopping is re-checked by the while
                flush_queued();
                continue;
            }
            if (fd == listen_fd) {
                accept_all();
                continue;
            }
            const auto it = by_fd.find(fd);
            if (it == by_fd.end()) continue;  // closed earlier in this batch
            const std::shared_ptr<Conn> c = it->second;
            if ((ev & (EPOLLHUP | EPOLLERR)) != 0) {  // peer gone: nobody to answer
                close_conn(*c, (ev & EPOLLERR) != 0 ? &n.disconnected_error : nullptr);
                continue;
            }
            if ((ev & EPOLLOUT) != 0) on_writable(*c);
            if (c->fd >= 0 && (ev & (EPOLLIN | EPOLLRDHUP)) != 0) on_readable(*c);
        }
        on_timeouts();
        graveyard.clear();
    }
}

// Until the first request deadline, the paused listener's retry or the first held client's
// write; -1 (forever) when none.
int Server::Impl::wait_timeout_ms() {
    std::optional<Clock::time_point> next;
    if (!awaiting.empty()) next = awaiting.front()->request_deadline;
    if (listener_paused) next = next ? std::min(*next, listener_retry) : listener_retry;
    {
        std::lock_guard fl(flush_mu);
        if (!held.empty()) next = next ? std::min(*next, held.begin()->first) : held.begin()->first;
        planned_wake = next.value_or(Clock::time_point::max());
    }
    if (!next) return -1;
    // Rounded up: waking a little early would only make a zero timeout, a spin.
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(*next - Clock::now()).count();
    return static_cast<int>(std::clamp<std::int64_t>(ms, 0, INT_MAX));
}

void Server::Impl::on_timeouts() {
    const auto now = Clock::now();
    while (!awaiting.empty() && awaiting.front()->request_deadline <= now) {
        const std::shared_ptr<Conn> c = awaiting.front();
        got_request(*c);  // off the list first, whatever close_conn does
        close_conn(*c, &n.disconnected_idle,
                   "closing: no request within " + seconds_text(opt.first_request_timeout_s) +
                       " s of connecting");
    }
    if (listener_paused && listener_retry <= now) resume_listener();
    write_held(now);
}

bool Server::Impl::hold(const std::shared_ptr<Conn>& cp) {
    cp->held = true;
    const auto due =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double, std::milli>(cp->spec.batch_ms));
    std::lock_guard fl(flush_mu);  // order: client mutex, then flush_mu
    held.emplace(due, cp);
    return due < planned_wake;
}

void Server::Impl::write_held(Clock::time_point now) {
    std::vector<std::shared_ptr<Conn>> due;
    {
        std::lock_guard fl(flush_mu);
        auto end = held.upper_bound(now);
        for (auto it = held.begin(); it != end; ++it)
            if (auto c = it->second.lock()) due.push_back(std::move(c));
        held.erase(held.begin(), end);
    }
    for (const auto& c : due) {
        std::lock_guard lk(c->mu);
        c->held = false;
        flush_locked(*c);
    }
}

// ---- accepting ---------------------------------------------------------------------------

void Server::Impl::accept_all() {
    for (int i = 0; i < kAcceptBatch; ++i) {  // more wait: the listener stays readable
        const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd >= 0) {
            end_episode(no_fds, "accepting clients again");
            admit(fd);
            continue;
        }
        if (errno == EINTR || errno == ECONNABORTED) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return;
        // Returning would spin: the client stays queued and the listener readable.
        if ((errno == EMFILE || errno == ENFILE) && refuse_for_want_of_fds()) continue;
        pause_listener(errno);
        return;
    }
}

// The reserve-fd trick: give up the spare descriptor to accept the waiting client, tell it
// why, close it and take the spare back. False when that failed (the caller pauses).
bool Server::Impl::refuse_for_want_of_fds() {
    if (reserve_fd < 0) return false;
    const int why = errno;
    close(reserve_fd);
    const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
    const int accept_err = errno;
    if (fd >= 0) {
        start_episode(no_fds, std::string("out of file descriptors (") + std::strerror(why) +
                                  ") with " + std::to_string(by_fd.size()) +
                                  " clients: refusing new ones until some leave");
        ++n.rejected_fd;
        ++no_fds.refused;
        refuse(fd, dialect.error("imud is out of file descriptors; try again later"));
    }
    reserve_fd = open_reserve();
    if (reserve_fd < 0) return false;
    errno = accept_err;
    return fd >= 0 || accept_err == EAGAIN || accept_err == EWOULDBLOCK ||
           accept_err == ECONNABORTED;
}

// accept4 cannot get a descriptor (or memory) even with the reserve trick: stop polling the
// listener until a client leaves or kListenerRetry passes; queued clients wait meanwhile.
void Server::Impl::pause_listener(int err) {
    start_episode(no_fds, std::string("cannot accept clients (") + std::strerror(err) + ") with " +
                              std::to_string(by_fd.size()) +
                              " clients: not accepting until some leave");
    epoll_event ev{};
    ev.data.fd = listen_fd;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_MOD, listen_fd, &ev) != 0) return;
    listener_paused = true;
    listener_retry = Clock::now() + kListenerRetry;
}

void Server::Impl::resume_listener() {
    if (reserve_fd < 0) reserve_fd = open_reserve();
    if (!listener_paused) return;
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.fd = listen_fd;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_MOD, listen_fd, &ev) == 0) {
        listener_paused = false;
    } else {
        listener_retry = Clock::now() + kListenerRetry;
    }
}

// A new connection: refused (ERROR, close) past a cap, else a client greeted with VERSION.
void Server::Impl::admit(int fd) {
    Peer peer = peer_credentials(fd);
    if (by_fd.size() >= opt.max_clients) {
        const std::string msg =
            "too many clients (at most " + std::to_string(opt.max_clients) + ")";
        start_episode(full, msg + ": refusing new ones until some leave");
        ++full.refused;
        ++n.rejected_full;  // before the close, which the client may see at once
        refuse(fd, dialect.error(msg));
        return;
    }
    UidSlots& slots = per_uid[peer.uid];
    if (opt.max_clients_per_uid > 0 && slots.clients >= opt.max_clients_per_uid) {
        const std::string msg = "too many connections from uid " + std::to_string(peer.uid) +
                                " (at most " + std::to_string(opt.max_clients_per_uid) + ")";
        start_episode(slots.full, msg + ": refusing more until some close");
        ++slots.full.refused;
        ++n.rejected_uid;
        refuse(fd, dialect.error(msg));
        return;
    }
    peer.privileged = compute_privileged(peer);
    add_client(fd, peer);
}

void Server::Impl::add_client(int fd, const Peer& peer) {
    auto c = std::make_shared<Conn>();
    c->fd = fd;
    c->peer = peer;
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLOUT | EPOLLRDHUP | EPOLLET;
    ev.data.fd = fd;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev) != 0) {
        close(fd);
        return;
    }
    by_fd[fd] = c;
    ++per_uid[peer.uid].clients;
    if (opt.first_request_timeout_s > 0) {  // same timeout for all: the list stays sorted
        const double s = std::min(opt.first_request_timeout_s, 1e8);  // no overflow below
        c->request_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(s));
        c->awaiting_request = true;
        c->awaiting_pos = awaiting.insert(awaiting.end(), c);
    }
    {
        std::unique_lock lk(clients_mu);
        clients.push_back(c);
    }
    ++n.accepted;
    std::lock_guard lk(c->mu);
    c->out = dialect.version();
    flush_locked(*c);
}

void Server::Impl::start_episode(Episode& e, const std::string& message) {
    if (e.on) return;
    e.on = true;
    e.refused = 0;
    warn(message);
}

void Server::Impl::end_episode(Episode& e, const std::string& what) {
    if (!e.on) return;
    e.on = false;
    warn(what + " (" + std::to_string(e.refused) + " refused meanwhile)");
}

void Server::Impl::warn(const std::string& message) const {
    if (!opt.log) return;
    try {
        opt.log(message);
    } catch (...) {  // a logging failure must not take the server thread down
    }
}

// A client left: a descriptor and a slot are free. Refusal episodes end at half the cap, so
// a client reconnecting at the edge of a cap does not log each time.
void Server::Impl::free_slot(uid_t uid) {
    if (stopping) return;  // close_all: nothing to accept any more
    resume_listener();
    if (full.on && by_fd.size() <= opt.max_clients / 2)
        end_episode(full, "accepting clients again");
    const auto it = per_uid.find(uid);
    if (it == per_uid.end()) return;
    UidSlots& slots = it->second;
    if (slots.clients > 0) --slots.clients;
    if (slots.full.on && slots.clients <= opt.max_clients_per_uid / 2) {
        end_episode(slots.full, "uid " + std::to_string(uid) + " may connect again");
    }
    if (slots.clients == 0 && !slots.full.on) per_uid.erase(it);
}

// The client has spoken the protocol: the first-request timeout no longer applies.
void Server::Impl::got_request(Conn& c) {
    if (!c.awaiting_request) return;
    c.awaiting_request = false;
    awaiting.erase(c.awaiting_pos);
}

// ---- input -------------------------------------------------------------------------------

void Server::Impl::on_readable(Conn& c) {
    if (c.input_paused || c.awaiting_reply || c.fd < 0) return;
    char buf[kReadChunk];
    for (;;) {
        if (!process_buffered(c)) return;  // closed or paused
        const ssize_t got = recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
        if (got > 0) {
            feed(c, buf, static_cast<std::size_t>(got));
            if (c.fd < 0) return;
            continue;
        }
        if (got == 0) {
            close_conn(c, nullptr);
            return;
        }
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) close_conn(c, &n.disconnected_error);
        return;
    }
}

void Server::Impl::feed(Conn& c, const char* data, std::size_t len) {
    std::string_view chunk(data, len);
    if (c.discarding) {
        const auto nl = chunk.find('\n');
        if (nl == std::string_view::npos) {
            c.discarded += len;
            if (c.discarded > opt.max_garbage_bytes) {
                close_conn(c, &n.disconnected_flood,
                           "closing: more than " + std::to_string(opt.max_garbage_bytes) +
                               " bytes without a newline");
            }
            return;
        }
        c.discarding = false;
        c.discarded = 0;
        chunk.remove_prefix(nl + 1);
    }
    c.in.append(chunk);
}

// Handles the complete lines in c.in. Returns false when the connection was closed or its
// input paused (so the caller stops reading).
bool Server::Impl::process_buffered(Conn& c) {
    std::size_t start = 0;
    for (;;) {
        const auto nl = c.awaiting_reply
                            ? std::string::npos
                            : request_end(c.in, start, dialect.semicolon_ends_request());
        if (nl == std::string::npos) break;
        process_line(c, std::string_view(c.in).substr(start, nl - start));
        start = nl + 1;
        if (c.fd < 0) return false;
        std::lock_guard lk(c.mu);
        if (c.pending() > opt.client_buffer_bytes) {
            c.input_paused = true;  // resumed by on_writable once the client reads
            break;
        }
    }
    c.in.erase(0, start);
    if (c.input_paused || c.awaiting_reply) return false;  // resumed when the reply is sent
    if (c.in.size() > opt.max_request_bytes) {
        c.discarding = true;
        c.discarded = c.in.size();
        c.in.clear();
        bad_request(c, "request too long (more than " + std::to_string(opt.max_request_bytes) +
                           " bytes); the rest of the line is ignored");
        if (c.fd < 0) return false;
    }
    return true;
}

void Server::Impl::bad_request(Conn& c, const std::string& message) {
    ++n.bad_requests;
    if (++c.bad_streak > opt.max_bad_requests) {
        close_conn(c, &n.disconnected_flood,
                   "closing: " + std::to_string(c.bad_streak) + " bad requests in a row");
        return;
    }
    reply(c, dialect.error(message));
}

void Server::Impl::process_line(Conn& c, std::string_view line) {
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) return;  // blank: ignored
    ++n.requests;
    auto parsed = parse_request(line, opt.max_request_bytes);
    if (auto* err = std::get_if<std::string>(&parsed)) {
        bad_request(c, *err);
        return;
    }
    got_request(c);
    const Request& r = std::get<Request>(parsed);
    if (r.name == "VERSION") {
        c.bad_streak = 0;
        reply(c, dialect.version());
        return;
    }
    if (r.name == "WATCH") {
        WatchSpec current;
        {
            std::lock_guard lk(c.mu);
            current = c.spec;
        }
        auto applied = dialect.watch(r.args, current, [this](const std::string& d) {
            return handler.device_rate(d).has_value();
        });
        if (auto* err = std::get_if<std::string>(&applied)) {
            bad_request(c, *err);
            return;
        }
        c.bad_streak = 0;
        const WatchSpec& w = std::get<WatchSpec>(applied);
        // The reply goes out before any sample of the new watch: set the spec and queue the
        // reply under one lock hold.
        std::string lines;
        try {
            lines = dialect.watch_reply(w, handler.devices_line());
        } catch (const std::exception& e) {
            lines = dialect.error(std::string("internal error listing devices: ") + e.what());
        }
        std::lock_guard lk(c.mu);
        set_spec_locked(c, w);
        if (!c.dead) {
            const bool was_empty = c.pending() == 0;
            c.out += lines;
            if (was_empty) flush_locked(c);
        }
        return;
    }
    c.bad_streak = 0;
    if (is_privileged_request(r.name) && (opt.read_only || !c.peer.privileged)) {
        ++n.denied;
        reply(c, dialect.error(
                     "permission denied: " + r.name +
                     (opt.read_only ? std::string(" (a read-only listener)") : denied_suffix)));
        return;
    }
    if (ask_later(c, r)) return;
    std::string lines;
    try {
        for (const auto& l : handler.handle(r, c.peer)) lines += l;
    } catch (const std::exception& e) {  // a handler bug must not take the server down
        lines = dialect.error("internal error in ?" + r.name + ": " + e.what());
    }
    if (!lines.empty()) reply(c, lines);
}

// Offers the request to handle_later; while its reply is open, this client's next requests
// wait in c.in (so replies stay in order) and the others are served as usual. The Reply may
// be called from any thread, once: it queues the lines at once (like publish, so a reply
// given before a device's first sample is published reaches the client first) and wakes the
// server thread to read that client's next requests.
bool Server::Impl::ask_later(Conn& c, const Request& r) {
    const auto it = by_fd.find(c.fd);
    if (it == by_fd.end()) return false;
    std::weak_ptr<Conn> who = it->second;
    auto once = std::make_shared<std::atomic<bool>>(false);
    Reply deliver = [this, who, once](std::vector<std::string> lines) {
        if (once->exchange(true)) return;
        if (const std::shared_ptr<Conn> conn = who.lock()) {
            std::lock_guard lk(conn->mu);
            if (!conn->dead) {
                const bool was_empty = conn->pending() == 0;
                for (const auto& l : lines) conn->out += l;
                if (was_empty) flush_locked(*conn);
            }
        }
        {
            std::lock_guard lk(flush_mu);
            resumed.push_back(who);
        }
        wake(wake_fd);
    };
    c.awaiting_reply = true;
    bool taken = false;
    try {
        taken = handler.handle_later(r, c.peer, std::move(deliver));
    } catch (const std::exception& e) {
        c.awaiting_reply = false;
        reply(c, dialect.error("internal error in ?" + r.name + ": " + e.what()));
        return true;
    }
    if (!taken) c.awaiting_reply = false;
    return taken;
}

// Server thread: the clients whose open reply was sent read their next requests again.
void Server::Impl::resume_answered() {
    std::vector<std::weak_ptr<Conn>> batch;
    {
        std::lock_guard lk(flush_mu);
        batch.swap(resumed);
    }
    for (const auto& who : batch) {
        const std::shared_ptr<Conn> c = who.lock();
        if (!c || c->fd < 0) continue;  // the client left meanwhile
        c->awaiting_reply = false;
        on_readable(*c);
    }
}

// ---- output ------------------------------------------------------------------------------

void Server::Impl::flush_locked(Conn& c) {
    for (;;) {
        while (c.pending() > 0 && !c.dead) {
            ++n.sends;  // before: whoever reads the data sees the count already
            const ssize_t k =
                send(c.fd, c.out.data() + c.out_off, c.pending(), MSG_NOSIGNAL | MSG_DONTWAIT);
            if (k > 0) {
                c.out_off += static_cast<std::size_t>(k);
                continue;
            }
            if (k < 0 && errno == EINTR) continue;
            if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;  // EPOLLOUT resumes
            c.dead = true;  // EPIPE, ECONNRESET: the server thread reaps it on EPOLLHUP
        }
        if (c.dead) {
            c.out.clear();
            c.out_off = 0;
            return;
        }
        if (c.pending() == 0) {
            c.out.clear();
            c.out_off = 0;
        } else if (c.out_off > kReadChunk * 16) {
            c.out.erase(0, c.out_off);  // keep the buffer from growing by its sent prefix
            c.out_off = 0;
        }
        // Drained to half: report what was lost, then take samples again.
        if (c.overflowing && c.pending() <= opt.client_buffer_bytes / 2) {
            c.overflowing = false;
            const bool was_empty = c.pending() == 0;
            for (const auto& [dev, lost] : c.lost) c.out += dialect.overflow(dev, lost);
            c.lost.clear();
            if (was_empty) continue;  // try to send the OVERFLOW right away
        }
        return;
    }
}

void Server::Impl::reply(Conn& c, const std::string& lines) {
    {
        std::lock_guard lk(c.mu);
        if (c.dead) return;
        // Replies are not dropped like samples, but a client that sends requests and never
        // reads the answers must not grow its buffer without bound.
        if (c.pending() + lines.size() <= 2 * opt.client_buffer_bytes) {
            const bool was_empty = c.pending() == 0;
            c.out += lines;
            if (was_empty || c.held) flush_locked(c);  // a reply is not held for batch_ms
            return;
        }
    }
    close_conn(c, &n.disconnected_slow);
}

void Server::Impl::on_writable(Conn& c) {
    bool resume = false;
    {
        std::lock_guard lk(c.mu);
        // A held client's lines all wait for its batch_ms (nothing of them was sent yet).
        if (!c.held) flush_locked(c);
        resume = c.input_paused && c.pending() <= opt.client_buffer_bytes;
    }
    if (resume) {
        c.input_paused = false;
        on_readable(c);
    }
}

void Server::Impl::set_spec_locked(Conn& c, const WatchSpec& w) {
    if (c.spec.enable != w.enable) {  // watching counts the clients with enable set
        if (w.enable)
            ++watching;
        else
            --watching;
    }
    c.spec = w;
}

void Server::Impl::close_conn(Conn& c, std::atomic<std::uint64_t>* reason,
                              const std::string& farewell) {
    if (c.fd < 0) return;
    if (reason != nullptr) ++*reason;
    const int fd = c.fd;
    epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
    {
        std::lock_guard lk(c.mu);
        if (!farewell.empty() && !c.dead) {  // best effort: say why, without waiting
            const std::string msg = dialect.error(farewell);
            (void)send(fd, msg.data(), msg.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        }
        if (c.spec.enable) --watching;
        c.spec.enable = false;
        c.dead = true;
        close(fd);
        c.fd = -1;
    }
    const auto it = by_fd.find(fd);
    if (it != by_fd.end()) {
        graveyard.push_back(it->second);  // events of this batch may still name it
        by_fd.erase(it);
    }
    got_request(c);
    free_slot(c.peer.uid);
    std::unique_lock lk(clients_mu);
    clients.erase(std::remove_if(clients.begin(), clients.end(),
                                 [&](const std::shared_ptr<Conn>& p) { return p.get() == &c; }),
                  clients.end());
}

void Server::Impl::flush_queued() {
    eventfd_t count = 0;
    eventfd_read(wake_fd, &count);  // resets it; EAGAIN (nothing queued) is fine
    std::vector<std::shared_ptr<Conn>> batch;
    {
        std::lock_guard lk(flush_mu);
        batch.swap(to_flush);
    }
    for (const auto& c : batch) {
        std::lock_guard lk(c->mu);
        c->flush_queued = false;
        flush_locked(*c);
    }
    resume_answered();
}

void Server::Impl::close_all() {
    std::vector<std::shared_ptr<Conn>> all;
    for (auto& [fd, c] : by_fd) all.push_back(c);
    for (auto& c : all) close_conn(*c, nullptr);
    graveyard.clear();
}

// ---- public API --------------------------------------------------------------------------

Server::Server(ServerOptions options, Handler& handler)
    : impl_(std::make_unique<Impl>(std::move(options), handler)) {
    Impl& m = *impl_;
    m.open_socket();
    auto fail = [&](const std::string& what) {
        const int err = errno;
        if (m.epoll_fd >= 0) close(m.epoll_fd);
        if (m.wake_fd >= 0) close(m.wake_fd);
        if (m.reserve_fd >= 0) close(m.reserve_fd);
        close(m.listen_fd);
        if (m.created_path) unlink(m.opt.path.c_str());
        throw sys_error(err, what);
    };
    m.epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    if (m.epoll_fd < 0) fail("epoll_create1 for " + m.opt.path);
    m.wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (m.wake_fd < 0) fail("eventfd for " + m.opt.path);
    m.reserve_fd = open_reserve();
    if (m.reserve_fd < 0) fail("cannot open /dev/null (the spare descriptor) for " + m.opt.path);
    for (int fd : {m.listen_fd, m.wake_fd}) {
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.fd = fd;
        if (epoll_ctl(m.epoll_fd, EPOLL_CTL_ADD, fd, &ev) != 0) fail("epoll_ctl for " + m.opt.path);
    }
    if (m.opt.privileged_group != kNoGroup) {
        m.denied_suffix = " needs root or group " + group_name(m.opt.privileged_group);
    } else if (geteuid() != 0) {
        m.denied_suffix = " needs root or uid " + std::to_string(geteuid()) + " (imud's user)";
    } else {
        m.denied_suffix = " needs root";
    }
}

Server::~Server() { stop(); }

void Server::start() {
    if (impl_->thread.joinable() || impl_->stopped) return;
    impl_->thread = std::thread([this] { impl_->loop(); });
}

void Server::stop() {
    Impl& m = *impl_;
    if (m.stopped) return;
    m.stopped = true;
    m.stopping = true;
    wake(m.wake_fd);
    if (m.thread.joinable()) m.thread.join();
    m.close_all();
    close(m.listen_fd);
    if (m.created_path) unlink(m.opt.path.c_str());
    close(m.epoll_fd);
    close(m.wake_fd);
    if (m.reserve_fd >= 0) close(m.reserve_fd);
    m.reserve_fd = -1;
}

void Server::publish(const SampleReport& r, double device_rate_hz) {
    Impl& m = *impl_;
    if (m.watching.load(std::memory_order_relaxed) == 0) return;
    ++m.n.samples_published;
    std::array<std::string, kAllStreams.size()> lines;  // encoded at most once each
    bool queued = false;  // some client's flush went to the server thread
    std::size_t direct_left = m.opt.direct_writes;
    std::shared_lock list_lock(m.clients_mu);
    for (const auto& cp : m.clients) {
        Conn& c = *cp;
        std::lock_guard lk(c.mu);
        if (c.dead || !c.spec.enable) continue;
        std::size_t total = 0;
        std::uint8_t wanted = 0;
        for (std::size_t i = 0; i < kAllStreams.size(); ++i) {
            if (!wants(c.spec, kAllStreams[i], r.device, r.seq, device_rate_hz)) continue;
            if (lines[i].empty()) {
                m.dialect.encode(lines[i], r, kAllStreams[i]);
                if (lines[i].empty()) continue;  // a stream this dialect does not have
                ++m.n.lines_encoded;
            }
            wanted = static_cast<std::uint8_t>(wanted | (1u << i));
            total += lines[i].size();
        }
        if (wanted == 0) continue;
        // Whole samples only: either every line of this sample fits, or none is queued.
        if (c.overflowing || c.pending() + total > m.opt.client_buffer_bytes) {
            c.overflowing = true;
            ++c.lost[r.device];
            ++m.n.samples_dropped;
            continue;
        }
        const bool was_empty = c.pending() == 0;
        for (std::size_t i = 0; i < kAllStreams.size(); ++i) {
            if ((wanted & (1u << i)) == 0) continue;
            c.out += lines[i];
            ++m.n.lines_sent;
        }
        if (!was_empty) continue;  // a write is pending already (or this batch's end does)
        if (c.spec.batch_ms > 0) {
            if (!c.held) queued = m.hold(cp) || queued;
        } else if (m.batching)
            m.batch_written.push_back(cp);
        else
            queued = m.start_write(cp, direct_left) || queued;
    }
    if (queued) wake(m.wake_fd);
}

bool Server::Impl::start_write(const std::shared_ptr<Conn>& cp, std::size_t& direct_left) {
    Conn& c = *cp;
    if (direct_left > 0) {
        --direct_left;
        flush_locked(c);
        return false;
    }
    if (c.flush_queued) return false;
    c.flush_queued = true;
    std::lock_guard fl(flush_mu);  // order: client mutex, then flush_mu
    to_flush.push_back(cp);
    return true;
}

void Server::begin_batch() { impl_->batching = true; }

void Server::end_batch() {
    Impl& m = *impl_;
    m.batching = false;
    bool queued = false;
    std::size_t direct_left = m.opt.direct_writes;
    for (const auto& cp : m.batch_written) {
        std::lock_guard lk(cp->mu);
        if (!cp->dead && cp->pending() > 0) queued = m.start_write(cp, direct_left) || queued;
    }
    m.batch_written.clear();
    if (queued) wake(m.wake_fd);
}

void Server::broadcast(const std::string& line) {
    Impl& m = *impl_;
    if (m.watching.load() == 0 || !m.dialect.forwards_events()) return;
    std::shared_lock list_lock(m.clients_mu);
    for (const auto& cp : m.clients) {
        Conn& c = *cp;
        std::lock_guard lk(c.mu);
        if (c.dead || !c.spec.enable) continue;
        if (c.pending() + line.size() > 2 * m.opt.client_buffer_bytes) {
            c.dead = true;  // the client is not reading at all; EPOLLHUP or its next read reaps it
            ++m.n.disconnected_slow;
            shutdown(c.fd, SHUT_RDWR);
            continue;
        }
        const bool was_empty = c.pending() == 0;
        c.out += line;
        if (was_empty || c.held) m.flush_locked(c);  // events are not held for batch_ms
    }
}

std::size_t Server::client_count() const {
    std::shared_lock lk(impl_->clients_mu);
    return impl_->clients.size();
}

std::map<std::string, std::uint64_t> Server::stats() const {
    const Impl& m = *impl_;
    std::map<std::string, std::uint64_t> s;
    s["clients"] = client_count();
    s["watching"] = m.watching.load();
    s["accepted"] = m.n.accepted;
    s["rejected_full"] = m.n.rejected_full;
    s["requests"] = m.n.requests;
    s["bad_requests"] = m.n.bad_requests;
    s["denied"] = m.n.denied;
    s["samples_published"] = m.n.samples_published;
    s["lines_encoded"] = m.n.lines_encoded;
    s["lines_sent"] = m.n.lines_sent;
    s["dropped"] = m.n.samples_dropped;
    s["disconnected_flood"] = m.n.disconnected_flood;
    s["disconnected_slow"] = m.n.disconnected_slow;
    s["disconnected_error"] = m.n.disconnected_error;
    s["rejected_uid"] = m.n.rejected_uid;
    s["rejected_fd"] = m.n.rejected_fd;
    s["disconnected_idle"] = m.n.disconnected_idle;
    s["sends"] = m.n.sends;
    return s;
}

const std::string& Server::path() const { return impl_->opt.path; }

}  // namespace imud::ipc
