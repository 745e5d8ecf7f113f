// Numbers in messages, the same everywhere: "1", "0.5", "1e-06" (ten significant digits, no
// trailing zeros), so an error about a range or a retry period reads the way it was written;
// register values, addresses and HID codes in hex: "0x68", "0x200073"; and USB IDs read back.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

namespace imud {

inline std::string format_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

/// "0x" and at least `digits` hex digits.
inline std::string format_hex(unsigned v, int digits = 1) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%0*x", digits, v);
    return buf;
}

/// A register value or address: "0x0c".
inline std::string format_hex_byte(unsigned v) { return format_hex(v & 0xffu, 2); }

/// A USB VID or PID as sysfs (idVendor) and URIs write it: 1 to 4 hex digits, no "0x".
inline std::optional<std::uint16_t> parse_hex16(std::string_view s) {
    if (s.empty() || s.size() > 4) return std::nullopt;
    unsigned v = 0;
    for (char c : s) {
        const int d = (c >= '0' && c <= '9')   ? c - '0'
                      : (c >= 'a' && c <= 'f') ? c - 'a' + 10
                      : (c >= 'A' && c <= 'F') ? c - 'A' + 10
                                               : -1;
        if (d < 0) return std::nullopt;
        v = v * 16 + static_cast<unsigned>(d);
    }
    return static_cast<std::uint16_t>(v);
}

}  // namespace imud
