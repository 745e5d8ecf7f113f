// Plays a BNO055 in UART mode on the master side of a pseudo-terminal: requests parsed as the
// datasheet's 4.7 frames, applied to the register model (tests/chip_models/bno055_model), the
// response written back. Runs its own thread until destroyed.
#pragma once

#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "devices/serial/bno055_uart.hpp"
#include "tests/chip_models/bno055_model.hpp"

namespace imud::test {

class Bno055UartPlayer {
public:
    Bno055UartPlayer() {
        int slave = -1;
        char name[128] = {};
        if (::openpty(&master_, &slave, name, nullptr, nullptr) != 0)
            throw std::runtime_error("openpty");
        termios t{};
        ::tcgetattr(slave, &t);
        ::cfmakeraw(&t);
        ::tcsetattr(slave, TCSANOW, &t);
        ::close(slave);  // imud opens it by name
        path = name;
        thread_ = std::thread([this] { run(); });
    }
    ~Bno055UartPlayer() {
        stop_ = true;
        thread_.join();
        ::close(master_);
    }

    /// Runs `f` on the model under the player's lock.
    void with_model(const std::function<void(models::Bno055Model&)>& f) {
        std::lock_guard lock(mu_);
        f(model);
    }
    std::size_t requests() {
        std::lock_guard lock(mu_);
        return requests_;
    }

    std::string path;
    models::Bno055Model model;          ///< touch only through with_model() once running
    std::atomic<int> over_run_next{0};  ///< answer this many requests with BUS_OVER_RUN_ERROR

private:
    void run() {
        std::vector<std::uint8_t> in;
        while (!stop_) {
            pollfd p{master_, POLLIN, 0};
            if (::poll(&p, 1, 20) <= 0) continue;
            std::uint8_t buf[256];
            const ssize_t n = ::read(master_, buf, sizeof buf);
            if (n <= 0) continue;  // no slave open yet (EIO) or a hangup: wait for the next
            in.insert(in.end(), buf, buf + n);
            serve(in);
        }
    }

    void serve(std::vector<std::uint8_t>& in) {
        namespace u = serial::bno055_uart;
        for (;;) {
            while (!in.empty() && in[0] != u::kStart) in.erase(in.begin());
            if (in.size() < 4) return;
            const bool write = in[1] == u::kOpWrite;
            const std::uint8_t reg = in[2], len = in[3];
            if (write && in.size() < 4u + len) return;
            std::vector<std::uint8_t> out;
            {
                std::lock_guard lock(mu_);
                ++requests_;
                if (over_run_next > 0) {
                    --over_run_next;
                    out = {u::kStatusResponse, u::kBusOverRun};
                } else if (write) {
                    for (std::uint8_t i = 0; i < len; ++i)
                        model.write(static_cast<std::uint8_t>(reg + i), in[4 + i]);
                    out = {u::kStatusResponse, u::kWriteSuccess};
                } else {
                    out = {u::kReadResponse, len};
                    for (std::uint8_t i = 0; i < len; ++i)
                        out.push_back(model.read(static_cast<std::uint8_t>(reg + i)));
                }
            }
            in.erase(in.begin(), in.begin() + (write ? 4 + len : 4));
            std::size_t off = 0;
            while (off < out.size()) {
                const ssize_t n = ::write(master_, out.data() + off, out.size() - off);
                if (n <= 0) return;
                off += static_cast<std::size_t>(n);
            }
        }
    }

    int master_ = -1;
    std::mutex mu_;
    std::size_t requests_ = 0;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace imud::test
