// Text helpers: lists in messages ("vectornav, witmotion, mip, text"), trimming. Header-only and
// free of project includes, so the daemon and imuctl use it too (ipc/ has no list to join).
#pragma once

#include <string>
#include <string_view>

namespace imud {

/// `s` without leading and trailing spaces and tabs.
inline std::string_view trim_blanks(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

/// The items joined by `sep`; each item is what `name` makes of it (anything a std::string can
/// be appended with: std::string, const char*, std::string_view).
template <class Range, class Name>
std::string join(const Range& items, std::string_view sep, Name name) {
    std::string s;
    bool first = true;
    for (const auto& item : items) {
        if (!first) s += sep;
        s += name(item);
        first = false;
    }
    return s;
}

/// The items (strings or string literals) joined by `sep`.
template <class Range>
std::string join(const Range& items, std::string_view sep = ", ") {
    return join(
        items, sep, [](const auto& item) -> const auto& { return item; });
}

}  // namespace imud
