// Numbers in messages, the same everywhere: "1", "0.5", "1e-06" (ten significant digits, no
// trailing zeros), so an error about a range or a retry period reads the way it was written;
// register values, addresses and HID codes in hex: "0x68", "0x200073".
#pragma once

#include <cstdio>
#include <string>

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

}  // namespace imud
