// A RegisterBus over the BNO055's UART protocol (bno055_uart.hpp): the chip core
// (devices/chips/bosch/bno055) reads its registers through a tty exactly as over I2C, one
// request and one response at a time. Owns the tty (raw 8N1, exclusive: serial::open_tty).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "devices/regbus/register_bus.hpp"
#include "devices/serial/bno055_uart.hpp"

namespace imud::serial {

class Bno055UartBus final : public bus::RegisterBus {
public:
    /// Opens `path` at `baud` (DeviceError when it cannot). `timeout`: how long a response
    /// may take before the transfer fails (BusError).
    Bno055UartBus(const std::string& path, long baud,
                  std::chrono::milliseconds timeout = std::chrono::milliseconds(100));
    ~Bno055UartBus() override;

    std::string name() const override { return path_; }
    /// In pieces of ≤ 128 bytes; a BUS_OVER_RUN_ERROR answer is asked again a few times.
    void read(std::uint8_t reg, std::span<std::uint8_t> out) override;
    void write(std::uint8_t reg, std::span<const std::uint8_t> data) override;
    std::size_t max_burst() const override { return bno055_uart::kMaxLen; }

    std::uint64_t garbage_bytes() const { return parser_.garbage_bytes(); }
    std::uint64_t retries() const { return retries_; }
    /// uart_retries, uart_garbage_bytes.
    std::map<std::string, std::uint64_t> stats() const override {
        return {{"uart_retries", retries_}, {"uart_garbage_bytes", parser_.garbage_bytes()}};
    }

private:
    bno055_uart::Response transact(const std::vector<std::uint8_t>& request, const char* what,
                                   std::uint8_t reg);
    void send(const std::vector<std::uint8_t>& bytes, const char* what, std::uint8_t reg);
    bno055_uart::Response receive(const char* what, std::uint8_t reg);
    [[noreturn]] void fail(const char* what, std::uint8_t reg, const std::string& why);

    std::string path_;
    int fd_ = -1;
    std::chrono::milliseconds timeout_;
    bno055_uart::ResponseParser parser_;
    std::uint64_t retries_ = 0;
};

}  // namespace imud::serial
