// The position of a menu control's value among the chip's names for it (ODR, range, filter
// menus), for the chip cores' set_control.
#pragma once

#include <array>
#include <cstddef>
#include <string>

namespace imud::chips {

/// The index of `v` in `names`; N when absent (check_control_value() has refused it already).
template <std::size_t N>
std::size_t menu_index(const std::array<const char*, N>& names, const std::string& v) {
    for (std::size_t i = 0; i < N; ++i)
        if (v == names[i]) return i;
    return N;
}

}  // namespace imud::chips
