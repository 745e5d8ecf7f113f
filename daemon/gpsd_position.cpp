#include "daemon/gpsd_position.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <system_error>

#include "daemon/log.hpp"
#include "ipc/tcp_connect.hpp"

namespace imud {

namespace {

constexpr int kRetryMs = 5000;
constexpr int kConnectTimeoutMs = 3000;
// gpsd's longest objects (SKY with many satellites) are a few kB; a line longer than this is
// not gpsd, and the connection is dropped rather than buffered without end.
constexpr std::size_t kMaxLine = 64 * 1024;
constexpr char kWatch[] = "?WATCH={\"enable\":true,\"json\":true};\n";

}  // namespace

GpsdPosition::GpsdPosition(std::string host_port, Declination& dec)
    : host_port_(std::move(host_port)), dec_(dec) {
    stop_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (stop_fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
    thread_ = std::thread([this] { run(); });
}

GpsdPosition::~GpsdPosition() {
    eventfd_write(stop_fd_, 1);
    thread_.join();
    ::close(stop_fd_);
}

bool GpsdPosition::wait_stop(int timeout_ms) const {
    pollfd p{stop_fd_, POLLIN, 0};
    return ::poll(&p, 1, timeout_ms) > 0;
}

void GpsdPosition::run() {
    std::string last_error;  // logged once per kind of failure, not every retry
    for (;;) {
        int fd = -1;
        try {
            fd = ipc::connect_tcp(host_port_, kConnectTimeoutMs);
        } catch (const std::exception& e) {
            if (e.what() != last_error)
                log::warn("position: gpsd " + host_port_ + ": " + e.what() + "; retrying every " +
                          std::to_string(kRetryMs / 1000) + " s");
            last_error = e.what();
        }
        if (fd >= 0) {
            last_error.clear();
            log::info("position: reading fixes from gpsd " + host_port_);
            read_session(fd);
            ::close(fd);
        }
        if (wait_stop(kRetryMs)) return;
    }
}

// One connection: WATCH, then lines until gpsd goes away or imud stops.
void GpsdPosition::read_session(int fd) {
    if (::send(fd, kWatch, sizeof kWatch - 1, MSG_NOSIGNAL) < 0) {
        log::warn("position: gpsd " + host_port_ + ": " + std::strerror(errno));
        return;
    }
    std::string buf;
    char chunk[4096];
    for (;;) {
        pollfd p[2] = {{fd, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
        if (::poll(p, 2, -1) < 0 && errno != EINTR) return;
        if (p[1].revents) return;
        if (!p[0].revents) continue;
        const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
        if (n <= 0) {
            log::warn("position: gpsd " + host_port_ + " closed the connection");
            return;
        }
        buf.append(chunk, static_cast<std::size_t>(n));
        for (std::size_t nl; (nl = buf.find('\n')) != std::string::npos; buf.erase(0, nl + 1))
            if (auto fix = ipc::parse_tpv(std::string_view(buf).substr(0, nl))) on_fix(*fix);
        if (buf.size() > kMaxLine) {
            log::warn("position: gpsd " + host_port_ + " sent a line over 64 KiB; reconnecting");
            return;
        }
    }
}

void GpsdPosition::on_fix(const ipc::GpsFix& f) {
    try {
        dec_.set_position({f.lat_deg, f.lon_deg, f.height_m}, unix_time_now());
    } catch (const std::invalid_argument& e) {
        log::warn(std::string("position: no declination for gpsd's fix: ") + e.what());
        return;
    }
    // Logged at the first fix and when the declination moved by a tenth of a degree.
    const double d = dec_.radians() * 180.0 / std::numbers::pi;
    if (!have_fix_ || std::fabs(d - logged_decl_deg_) >= 0.1) {
        log::info("position from gpsd: " + dec_.describe());
        logged_decl_deg_ = d;
        have_fix_ = true;
    }
}

}  // namespace imud
