// BNO055 UART register bus; see bno055_uart_bus.hpp.
#include "devices/serial/bno055_uart_bus.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <thread>

#include "devices/format_number.hpp"
#include "devices/mono_clock.hpp"
#include "devices/serial/tty.hpp"

namespace imud::serial {

namespace u = bno055_uart;

namespace {
constexpr int kOverRunTries = 5;  // the chip answers BUS_OVER_RUN while its fusion is busy
}

Bno055UartBus::Bno055UartBus(const std::string& path, long baud, std::chrono::milliseconds timeout)
    : path_(path), fd_(open_tty(path, baud)), timeout_(timeout) {}

Bno055UartBus::~Bno055UartBus() {
    if (fd_ >= 0) ::close(fd_);
}

void Bno055UartBus::fail(const char* what, std::uint8_t reg, const std::string& why) {
    // What is still in flight belongs to the failed request: drop it so the next one starts
    // from a clean line.
    ::tcflush(fd_, TCIOFLUSH);
    parser_.reset();
    throw bus::BusError(path_ + ": " + what + " of register " + format_hex_byte(reg) +
                        " failed: " + why);
}

void Bno055UartBus::send(const std::vector<std::uint8_t>& bytes, const char* what,
                         std::uint8_t reg) {
    std::size_t off = 0;
    while (off < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
        if (n > 0) {
            off += static_cast<std::size_t>(n);
        } else if (n < 0 && errno == EAGAIN) {
            pollfd p{fd_, POLLOUT, 0};
            ::poll(&p, 1, static_cast<int>(timeout_.count()));
        } else if (n < 0 && errno != EINTR) {
            fail(what, reg, std::strerror(errno));
        }
    }
}

u::Response Bno055UartBus::receive(const char* what, std::uint8_t reg) {
    const std::int64_t deadline = mono_ns() + timeout_.count() * 1'000'000;
    std::array<std::uint8_t, 256> buf{};
    for (;;) {
        const std::int64_t left_ms = (deadline - mono_ns()) / 1'000'000;
        if (left_ms < 0)
            fail(what, reg, "no answer within " + std::to_string(timeout_.count()) + " ms");
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, static_cast<int>(left_ms) + 1);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) fail(what, reg, std::strerror(errno));
        if (r == 0) continue;
        if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) fail(what, reg, "hangup");
        // One byte at a time is not needed: a response is the last thing the chip sends, and
        // bytes after it would be garbage anyway.
        const ssize_t n = ::read(fd_, buf.data(), buf.size());
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
        if (n <= 0) fail(what, reg, n == 0 ? "end of file" : std::strerror(errno));
        std::size_t used = 0;
        if (auto resp = parser_.feed({buf.data(), static_cast<std::size_t>(n)}, used))
            return std::move(*resp);
    }
}

u::Response Bno055UartBus::transact(const std::vector<std::uint8_t>& request, const char* what,
                                    std::uint8_t reg) {
    for (int attempt = 1;; ++attempt) {
        parser_.reset();
        send(request, what, reg);
        u::Response resp = receive(what, reg);
        if (resp.is_data || resp.status != u::kBusOverRun || attempt == kOverRunTries) return resp;
        ++retries_;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
}

void Bno055UartBus::read(std::uint8_t reg, std::span<std::uint8_t> out) {
    for (std::size_t i = 0; i < out.size(); i += u::kMaxLen) {
        const auto at = static_cast<std::uint8_t>(reg + i);
        const std::size_t n = std::min(u::kMaxLen, out.size() - i);
        const u::Response resp = transact(u::read_request(at, n), "read", at);
        if (!resp.is_data) fail("read", at, u::status_name(resp.status));
        if (resp.data.size() != n)
            fail("read", at,
                 std::to_string(resp.data.size()) + " bytes, asked " + std::to_string(n));
        std::copy(resp.data.begin(), resp.data.end(), out.begin() + static_cast<std::ptrdiff_t>(i));
    }
}

void Bno055UartBus::write(std::uint8_t reg, std::span<const std::uint8_t> data) {
    for (std::size_t i = 0; i < data.size(); i += u::kMaxLen) {
        const auto at = static_cast<std::uint8_t>(reg + i);
        const auto piece = data.subspan(i, std::min(u::kMaxLen, data.size() - i));
        const u::Response resp = transact(u::write_request(at, piece), "write", at);
        if (resp.is_data) fail("write", at, "a read response to a write");
        if (resp.status != u::kWriteSuccess) fail("write", at, u::status_name(resp.status));
    }
}

}  // namespace imud::serial
