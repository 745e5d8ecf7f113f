// The data-ready line of the bus tests: a pipe, each 8-byte write one edge carrying its
// CLOCK_MONOTONIC time, behind the gpio::EventSource the reader loop waits on.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "devices/gpio/data_ready.hpp"

namespace imud::test {

class PipeEvents final : public gpio::EventSource {
public:
    PipeEvents() {
        if (::pipe2(fds_, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("pipe2");
    }
    ~PipeEvents() override {
        ::close(fds_[0]);
        ::close(fds_[1]);
    }
    PipeEvents(const PipeEvents&) = delete;
    PipeEvents& operator=(const PipeEvents&) = delete;

    int write_fd() const { return fds_[1]; }
    int fd() const override { return fds_[0]; }
    std::string name() const override { return "pipe"; }
    std::optional<std::int64_t> wait(std::chrono::nanoseconds timeout) override {
        pollfd p{fds_[0], POLLIN, 0};
        const auto ms = static_cast<int>((timeout.count() + 999'999) / 1'000'000);
        if (::poll(&p, 1, ms) <= 0) return std::nullopt;
        std::int64_t t = 0;
        if (::read(fds_[0], &t, sizeof t) != static_cast<ssize_t>(sizeof t)) return std::nullopt;
        return t;
    }

private:
    int fds_[2];
};

}  // namespace imud::test
