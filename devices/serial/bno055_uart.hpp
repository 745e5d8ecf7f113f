// The BNO055's UART protocol (datasheet BST-BNO055-DS000, 4.7 "UART protocol"), as pure frame
// functions: no fd, termios or thread (devices/serial/bno055_uart_bus owns the tty).
//   write: host AA 00 reg len data[len]  → chip EE status (01 = WRITE_SUCCESS)
//   read:  host AA 01 reg len            → chip BB len data[len], or EE status (an error)
// len is 1..128. Unlike the streaming protocols of devices/serial/, the chip says nothing
// unless asked: the bus sends one request and waits for its one response.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imud::serial::bno055_uart {

inline constexpr std::uint8_t kStart = 0xaa;
inline constexpr std::uint8_t kOpWrite = 0x00;
inline constexpr std::uint8_t kOpRead = 0x01;
inline constexpr std::uint8_t kReadResponse = 0xbb;
inline constexpr std::uint8_t kStatusResponse = 0xee;
inline constexpr std::size_t kMaxLen = 128;

enum Status : std::uint8_t {
    kWriteSuccess = 0x01,
    kReadFail = 0x02,
    kWriteFail = 0x03,
    kRegmapInvalidAddress = 0x04,
    kRegmapWriteDisabled = 0x05,
    kWrongStartByte = 0x06,
    kBusOverRun = 0x07,  ///< the chip was busy (fusion not ready): ask again
    kMaxLengthError = 0x08,
    kMinLengthError = 0x09,
    kReceiveCharacterTimeout = 0x0a,
};

/// "WRITE_SUCCESS", "BUS_OVER_RUN_ERROR", ...; "status 0x3c" for a code the datasheet has not.
std::string status_name(std::uint8_t status);

/// The request bytes. len / data.size() must be 1..kMaxLen (std::invalid_argument otherwise).
std::vector<std::uint8_t> read_request(std::uint8_t reg, std::size_t len);
std::vector<std::uint8_t> write_request(std::uint8_t reg, std::span<const std::uint8_t> data);

struct Response {
    bool is_data = false;  ///< BB: data holds the bytes read; EE: status holds the code
    std::uint8_t status = 0;
    std::vector<std::uint8_t> data;
};

/// Assembles one response from the bytes as they arrive. Bytes before a BB or EE header are
/// garbage (counted and dropped); a BB with length 0 or above kMaxLen is not a header either.
class ResponseParser {
public:
    /// Consumes bytes from `in` until a response is complete (returned; `used` says how many
    /// bytes that took) or `in` is exhausted (nullopt, all of it used).
    std::optional<Response> feed(std::span<const std::uint8_t> in, std::size_t& used);
    void reset();  ///< drop a half-received response (a new request)
    std::uint64_t garbage_bytes() const { return garbage_; }

private:
    enum class State { header, length_or_status, data } state_ = State::header;
    Response cur_;
    std::size_t want_ = 0;
    std::uint64_t garbage_ = 0;
};

}  // namespace imud::serial::bno055_uart
