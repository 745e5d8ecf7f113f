// The Unix-socket server: accepts clients, answers requests (VERSION and WATCH itself, the rest
// through the daemon's Handler), and fans the sample streams out to the watching clients.
//
// Threads: start() runs an epoll loop on its own thread (accept, read requests, call the
// Handler, flush pending output). publish() and broadcast() are called from other threads
// (the estimator); they never block on a client: each client has a bounded output buffer and
// a non-blocking socket; a full buffer drops whole samples and the client later gets OVERFLOW.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ipc/dialect.hpp"
#include "ipc/messages.hpp"
#include "ipc/request.hpp"

namespace imud::ipc {

/// Who is on the other end of a connection (from SO_PEERCRED at accept).
struct Peer {
    pid_t pid = 0;
    uid_t uid = 0;
    gid_t gid = 0;
    bool privileged = false;  ///< may send SET, RESET, ADD, REMOVE (the server enforces it)
};

/// Delivers the reply lines of a request answered later; callable once, from any thread.
using Reply = std::function<void(std::vector<std::string> lines)>;

/// Implemented by the daemon; every method is called on the server thread.
class Handler {
public:
    virtual ~Handler() = default;
    /// Every request except VERSION and WATCH (privileged ones only for privileged peers);
    /// returns the reply lines, each ending in '\n' (use json_line / encode_error).
    virtual std::vector<std::string> handle(const Request& r, const Peer& p) = 0;
    /// Asked first: a request whose answer takes long (ADD opens a device) returns true and
    /// calls `reply` when done, from any thread. The client's later requests wait until then,
    /// so replies keep their order; other clients are served meanwhile.
    virtual bool handle_later(const Request& /*r*/, const Peer& /*p*/, Reply /*reply*/) {
        return false;
    }
    /// The output rate [Hz] of the device called `device`, or nullopt when there is no such
    /// device. Used to validate WATCH's "device".
    virtual std::optional<double> device_rate(const std::string& device) = 0;
    /// The DEVICES object line (ending in '\n'), sent after every WATCH reply.
    virtual std::string devices_line() = 0;
};

struct ServerOptions {
    std::string path;    ///< socket path (also used in messages when listen_fd is given)
    int listen_fd = -1;  ///< an already listening socket (sd_listen_fds): adopted, never unlinked
    mode_t mode = 0660;  ///< socket file mode
    gid_t group = static_cast<gid_t>(-1);             ///< chown the socket to this group if set
    gid_t privileged_group = static_cast<gid_t>(-1);  ///< members may send privileged requests
    std::size_t max_clients = 1024;                   ///< more are accepted, told ERROR, closed
    /// Connections per peer uid, root's too (0 = no cap). Below max_clients, so one user's
    /// runaway or hostile program cannot take every slot; a refused client is told ERROR.
    std::size_t max_clients_per_uid = 64;
    /// A client that has sent no parsed request this long after connecting is told ERROR and
    /// closed (0 = never). Long enough for someone typing into socat by hand.
    double first_request_timeout_s = 30;
    std::size_t client_buffer_bytes = 256 * 1024;      ///< per-client output bound for samples
    std::size_t max_request_bytes = kMaxRequestBytes;  ///< longer request lines get ERROR
    std::size_t max_bad_requests = 32;                 ///< consecutive bad requests → disconnect
    std::size_t max_garbage_bytes = 64 * 1024;         ///< bytes without a newline → disconnect
    /// Per publish(), at most this many clients whose buffer was empty are written at once
    /// from the caller's thread (lowest latency); the others are handed to the server thread
    /// with one eventfd write. Each direct write costs the publisher a send (and often a
    /// context switch to the woken reader): ~1 ms per sample for 64 clients on a loaded
    /// 2-core machine, so the default bounds it. 0 = the server thread writes everything.
    std::size_t direct_writes = 8;
    /// Warnings for the daemon's log (one line, no '\n'), called on the server thread: once
    /// when the server starts refusing clients (out of file descriptors, a client cap
    /// reached) and once when it accepts again, never per client. Empty: silent.
    std::function<void(const std::string&)> log = nullptr;
    /// The protocol spoken; nullptr = imud's (docs/protocol.md). Must outlive the Server.
    const Dialect* dialect = nullptr;
    /// Privileged requests (SET, RESET, ADD, REMOVE) are refused for every peer: a listener
    /// for other software (the gpsd port) that must not change anything.
    bool read_only = false;
};

class Server {
public:
    /// Creates, binds and listens on options.path (or adopts options.listen_fd). If the path
    /// exists and nobody listens on it (a stale socket) it is replaced; if a server answers
    /// there, throws std::system_error "another imud is running on PATH". A missing parent
    /// directory is created (mode 0755). All errors are std::system_error naming the path.
    Server(ServerOptions options, Handler& handler);
    ~Server();  ///< stop()
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    /// Starts the server thread.
    void start();
    /// Stops the thread, closes every connection and the listening socket, and unlinks the
    /// socket path if this Server created it. Idempotent.
    void stop();

    /// Called for every sample (from any thread, typically the estimator's). Encodes each
    /// stream at most once, only if some client wants it, and queues the lines to those
    /// clients; where a client's buffer was empty it writes straight away (up to
    /// direct_writes clients) or wakes the server thread to. Never blocks on a client. Costs one
    /// atomic load when nobody watches.
    void publish(const SampleReport& r, double device_rate_hz);
    /// Brackets the publish() calls of one batch of samples (on the one publishing thread):
    /// lines are queued as they are published and each client is written once at
    /// end_batch(), so a FIFO's burst costs one send per client, not one per sample.
    void begin_batch();
    void end_batch();

    /// An event line (DEVICE ..., ending in '\n') to every watching client. Events are not
    /// dropped like samples; a client that lets them pile up past twice its buffer is closed.
    void broadcast(const std::string& line);

    /// Connected clients.
    std::size_t client_count() const;
    /// Counters: clients, watching, accepted, rejected_full, rejected_uid (per-uid cap),
    /// rejected_fd (out of descriptors), requests, bad_requests, denied, samples_published,
    /// lines_encoded, lines_sent, dropped (samples), disconnected_flood, disconnected_slow,
    /// disconnected_error, disconnected_idle (no request in time), sends (send() calls).
    std::map<std::string, std::uint64_t> stats() const;

    /// The socket path (as given).
    const std::string& path() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace imud::ipc
