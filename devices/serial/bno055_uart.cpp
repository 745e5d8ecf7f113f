// BNO055 UART frames; see bno055_uart.hpp.
#include "devices/serial/bno055_uart.hpp"

#include <algorithm>
#include <stdexcept>

#include "devices/format_number.hpp"

namespace imud::serial::bno055_uart {

std::string status_name(std::uint8_t status) {
    switch (status) {
        case kWriteSuccess: return "WRITE_SUCCESS";
        case kReadFail: return "READ_FAIL";
        case kWriteFail: return "WRITE_FAIL";
        case kRegmapInvalidAddress: return "REGMAP_INVALID_ADDRESS";
        case kRegmapWriteDisabled: return "REGMAP_WRITE_DISABLED";
        case kWrongStartByte: return "WRONG_START_BYTE";
        case kBusOverRun: return "BUS_OVER_RUN_ERROR";
        case kMaxLengthError: return "MAX_LENGTH_ERROR";
        case kMinLengthError: return "MIN_LENGTH_ERROR";
        case kReceiveCharacterTimeout: return "RECEIVE_CHARACTER_TIMEOUT";
        default: return "status " + format_hex_byte(status);
    }
}

namespace {
void check_len(std::size_t len) {
    if (len == 0 || len > kMaxLen)
        throw std::invalid_argument("bno055 uart: length " + std::to_string(len) +
                                    " outside 1..128");
}
}  // namespace

std::vector<std::uint8_t> read_request(std::uint8_t reg, std::size_t len) {
    check_len(len);
    return {kStart, kOpRead, reg, static_cast<std::uint8_t>(len)};
}

std::vector<std::uint8_t> write_request(std::uint8_t reg, std::span<const std::uint8_t> data) {
    check_len(data.size());
    // Sized once and filled in place: GCC 12 at -O2 takes insert() after a 4-byte initializer
    // list for an out-of-bounds memcpy (-Warray-bounds, a false positive).
    std::vector<std::uint8_t> out(4 + data.size());
    out[0] = kStart;
    out[1] = kOpWrite;
    out[2] = reg;
    out[3] = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), out.begin() + 4);
    return out;
}

void ResponseParser::reset() {
    state_ = State::header;
    cur_ = {};
    want_ = 0;
}

std::optional<Response> ResponseParser::feed(std::span<const std::uint8_t> in, std::size_t& used) {
    used = 0;
    while (used < in.size()) {
        const std::uint8_t b = in[used++];
        switch (state_) {
            case State::header:
                if (b == kReadResponse || b == kStatusResponse) {
                    cur_ = {};
                    cur_.is_data = b == kReadResponse;
                    state_ = State::length_or_status;
                } else {
                    ++garbage_;
                }
                break;
            case State::length_or_status:
                if (!cur_.is_data) {
                    cur_.status = b;
                    state_ = State::header;
                    return std::move(cur_);
                }
                if (b == 0 || b > kMaxLen) {  // not a length: the BB was noise
                    ++garbage_;
                    state_ = State::header;
                    --used;  // this byte may start the real response
                    break;
                }
                want_ = b;
                state_ = State::data;
                break;
            case State::data:
                cur_.data.push_back(b);
                if (cur_.data.size() == want_) {
                    state_ = State::header;
                    return std::move(cur_);
                }
                break;
        }
    }
    return std::nullopt;
}

}  // namespace imud::serial::bno055_uart
