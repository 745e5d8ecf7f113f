#include "ipc/nmea/nmea_output.hpp"

#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "ipc/sys_error.hpp"

namespace imud::ipc::nmea {
namespace {

constexpr double kNmeaRadToDeg = 57.29577951308232;
constexpr std::int64_t kNmeaSwitchNs = 2'000'000'000;

void nmea_close_fd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

int nmea_socket(int family, int type) {
    int fd = ::socket(family, type | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) throw sys_error(errno, "socket");
    return fd;
}

}  // namespace

NmeaOutput::NmeaOutput(NmeaOptions opts) : opts_(std::move(opts)) {}

NmeaOutput::~NmeaOutput() { stop(); }

std::string NmeaOutput::target() const {
    std::string t;
    for (const auto& u : opts_.udp) t += (t.empty() ? "udp " : ", udp ") + u.text;
    if (opts_.tcp) t += (t.empty() ? "tcp " : ", tcp ") + opts_.tcp->text;
    return t;
}

void NmeaOutput::start() {
    if (started_) return;
    try {
        wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
        if (wake_fd_ < 0) throw sys_error(errno, "eventfd");
        for (const auto& u : opts_.udp) {
            int& fd = u.addr.ss_family == AF_INET6 ? udp6_ : udp4_;
            if (fd >= 0) continue;
            fd = nmea_socket(u.addr.ss_family, SOCK_DGRAM);
            int one = 1;  // broadcast destinations (10.0.0.255) need it; unicast ignores it
            if (u.addr.ss_family == AF_INET)
                setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
        }
        if (opts_.tcp) {
            listen_fd_ = nmea_socket(opts_.tcp->addr.ss_family, SOCK_STREAM);
            int one = 1;
            setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
            if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&opts_.tcp->addr),
                       opts_.tcp->len) != 0)
                throw sys_error(errno, "tcp " + opts_.tcp->text);
            if (::listen(listen_fd_, 16) != 0) throw sys_error(errno, "listen");
        }
    } catch (...) {
        for (int* fd : {&wake_fd_, &udp4_, &udp6_, &listen_fd_}) nmea_close_fd(*fd);
        throw;
    }
    stopping_ = false;
    started_ = true;
    thread_ = std::thread([this] { run(); });
}

void NmeaOutput::stop() {
    if (!started_) return;
    stopping_ = true;
    eventfd_write(wake_fd_, 1);
    thread_.join();
    for (auto& c : clients_) nmea_close_fd(c.fd);
    clients_.clear();
    tcp_clients_ = 0;
    for (int* fd : {&wake_fd_, &udp4_, &udp6_, &listen_fd_}) nmea_close_fd(*fd);
    started_ = false;
}

void NmeaOutput::set_error(std::string e) {
    std::lock_guard lock(mu_);
    error_ = std::move(e);
}

std::string NmeaOutput::last_error() const {
    std::lock_guard lock(mu_);
    return error_;
}

std::map<std::string, std::uint64_t> NmeaOutput::stats() const {
    return {{"sentences_sent", sentences_},
            {"sent_bytes", bytes_},
            {"dropped", dropped_},
            {"send_errors", send_errors_},
            {"tcp_clients", tcp_clients_},
            {"tcp_clients_dropped", tcp_dropped_},
            {"tcp_clients_refused", tcp_refused_},
            {"heading_omitted", heading_omitted_},
            {"samples_ignored", ignored_}};
}

// Estimator thread: picks the device, averages the turn rate and, at the configured rate,
// queues one Report (a few multiplications; the sentences are made on the I/O thread).
void NmeaOutput::publish(const SampleReport& r, double device_rate_hz) {
    if (chosen_.empty()) chosen_ = opts_.device.empty() ? r.device : opts_.device;
    // Without a configured device, the first one that publishes; when it has been silent for
    // kNmeaSwitchNs (removed, unplugged) another one takes over.
    if (r.device != chosen_ && opts_.device.empty() && sent_any_ &&
        r.t_ns - last_chosen_ns_ > kNmeaSwitchNs) {
        chosen_ = r.device;
        sent_any_ = false;
        rate_sum_ = 0;
        rate_n_ = 0;
    }
    if (r.device != chosen_) {
        ++ignored_;
        if (!missing_reported_ && !sent_any_) {
            missing_reported_ = true;
            set_error("device '" + chosen_ + "' is not publishing (samples from '" + r.device +
                      "' ignored)");
        }
        return;
    }
    last_chosen_ns_ = r.t_ns;
    rate_sum_ += turn_rate(r.quat, r.gyro_corrected);
    ++rate_n_;
    const auto period_ns = static_cast<std::int64_t>(1e9 / opts_.rate_hz);
    const auto half_sample_ns =
        device_rate_hz > 0 ? static_cast<std::int64_t>(0.5e9 / device_rate_hz) : 0;
    if (sent_any_ && r.t_ns - last_sent_ns_ < period_ns - half_sample_ns) return;
    if (!sent_any_ && missing_reported_) set_error("");
    sent_any_ = true;
    last_sent_ns_ = r.t_ns;

    Report rep;
    if (r.heading_referenced())
        rep.heading_mag_deg = r.mag_heading * kNmeaRadToDeg;
    else if (opts_.kinds & (kind_bit(Kind::hdg) | kind_bit(Kind::hdm) | kind_bit(Kind::hdt)))
        ++heading_omitted_;
    // The daemon's declination (imud.conf [position] or the device's own) before the option's.
    rep.declination_deg =
        std::isfinite(r.declination) ? r.declination * kNmeaRadToDeg : opts_.declination_deg;
    const Tilt t = tilt_from_quat(r.quat);
    rep.pitch_deg = t.pitch * kNmeaRadToDeg;
    rep.roll_deg = t.roll * kNmeaRadToDeg;
    rep.rot_deg_min = rate_sum_ / static_cast<double>(rate_n_) * kNmeaRadToDeg * 60.0;
    rate_sum_ = 0;
    rate_n_ = 0;
    {
        std::lock_guard lock(mu_);
        if (queue_.size() >= opts_.queue_capacity) {
            ++dropped_;
            return;
        }
        queue_.push_back(rep);
    }
    eventfd_write(wake_fd_, 1);
}

void NmeaOutput::send_udp(const std::string& s) {
    for (const auto& u : opts_.udp) {
        const int fd = u.addr.ss_family == AF_INET6 ? udp6_ : udp4_;
        const ssize_t n = ::sendto(fd, s.data(), s.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                                   reinterpret_cast<const sockaddr*>(&u.addr), u.len);
        if (n == static_cast<ssize_t>(s.size())) {
            ++sentences_;
            bytes_ += s.size();
        } else {
            ++send_errors_;
            ++dropped_;
            set_error("udp " + u.text + ": " + std::strerror(errno));
        }
    }
}

void NmeaOutput::send_report(const Report& r) {
    for (const auto& s : encode(r, opts_.kinds, opts_.talker)) {
        send_udp(s);
        for (auto& c : clients_) {
            if (c.fd < 0) continue;
            // Flush first: only a client the kernel also cannot take more from is too slow.
            if (c.out.size() + s.size() > opts_.tcp_client_buffer && !client_write(c)) {
                nmea_close_fd(c.fd);
                continue;
            }
            if (c.out.size() + s.size() > opts_.tcp_client_buffer) {  // too slow: let it go
                nmea_close_fd(c.fd);
                ++tcp_dropped_;
                set_error("tcp client dropped: more than " +
                          std::to_string(opts_.tcp_client_buffer) + " bytes behind");
                continue;
            }
            c.out += s;
            ++sentences_;
            bytes_ += s.size();
        }
    }
}

void NmeaOutput::accept_clients() {
    for (;;) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
                set_error("tcp " + opts_.tcp->text + ": accept: " + std::strerror(errno));
            return;
        }
        if (clients_.size() >= opts_.max_tcp_clients) {
            ++tcp_refused_;  // before the close the client sees
            ::close(fd);
            continue;
        }
        clients_.push_back(Client{fd, {}, 0});
    }
}

// Reads and discards what a client sends; false when it closed or sent too much.
bool NmeaOutput::client_read(Client& c) {
    char buf[4096];
    for (int i = 0; i < 4; ++i) {  // at most 16 KiB per wake-up: no client holds the thread
        const ssize_t n = ::read(c.fd, buf, sizeof buf);
        if (n == 0) return false;
        if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
        c.input += static_cast<std::size_t>(n);
        if (c.input > opts_.tcp_input_limit) {
            ++tcp_dropped_;
            set_error("tcp client dropped: sent more than " +
                      std::to_string(opts_.tcp_input_limit) + " bytes");
            return false;
        }
    }
    return true;
}

bool NmeaOutput::client_write(Client& c) {
    while (!c.out.empty()) {
        const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
        if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
        c.out.erase(0, static_cast<std::size_t>(n));
    }
    return true;
}

void NmeaOutput::run() {
    std::vector<pollfd> fds;
    std::deque<Report> batch;
    while (!stopping_) {
        fds.clear();
        fds.push_back({wake_fd_, POLLIN, 0});
        if (listen_fd_ >= 0) fds.push_back({listen_fd_, POLLIN, 0});
        const std::size_t first_client = fds.size();
        for (const auto& c : clients_)
            fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
        if (::poll(fds.data(), fds.size(), -1) < 0) {
            if (errno == EINTR) continue;
            set_error(std::string("poll: ") + std::strerror(errno));
            return;
        }
        for (std::size_t i = 0; i < clients_.size(); ++i) {
            Client& c = clients_[i];
            const short ev = fds[first_client + i].revents;
            bool ok = true;
            if (ev & (POLLIN | POLLHUP | POLLERR)) ok = client_read(c) && !(ev & POLLERR);
            if (ok && (ev & POLLOUT)) ok = client_write(c);
            if (!ok) nmea_close_fd(c.fd);
        }
        if (listen_fd_ >= 0 && (fds[1].revents & POLLIN)) accept_clients();
        if (fds[0].revents & POLLIN) {
            eventfd_t v;
            eventfd_read(wake_fd_, &v);
            {
                std::lock_guard lock(mu_);
                batch.swap(queue_);
            }
            for (const auto& r : batch) send_report(r);
            batch.clear();
            for (auto& c : clients_)
                if (c.fd >= 0 && !client_write(c)) nmea_close_fd(c.fd);
        }
        std::erase_if(clients_, [](const Client& c) { return c.fd < 0; });
        tcp_clients_ = clients_.size();
    }
}

}  // namespace imud::ipc::nmea
