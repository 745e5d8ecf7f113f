#include "ipc/iso_time.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

namespace imud::ipc {
namespace {

constexpr std::int64_t kNsPerSec = 1'000'000'000;
constexpr std::int64_t kSecPerDay = 86'400;

// Floor division: times before 1970 belong to the day (second) that starts before them.
constexpr std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

// `width` decimal digits of v (0 <= v < 10^width), zero-padded, at p; returns the end.
char* put_digits(char* p, std::int64_t v, int width) {
    for (int i = width - 1; i >= 0; --i) {
        p[i] = static_cast<char>('0' + v % 10);
        v /= 10;
    }
    return p + width;
}

// "YYYY-MM-DDThh:mm:ss" of a second since the epoch.
void write_second(char* p, std::int64_t sec) {
    const std::int64_t day = floor_div(sec, kSecPerDay);
    const std::int64_t sod = sec - day * kSecPerDay;  // second of the day
    // The proleptic Gregorian date of a day count: std::chrono's calendar is pure arithmetic.
    const std::chrono::year_month_day ymd{
        std::chrono::sys_days{std::chrono::days{static_cast<int>(day)}}};
    p = put_digits(p, static_cast<int>(ymd.year()), 4);
    *p++ = '-';
    p = put_digits(p, static_cast<unsigned>(ymd.month()), 2);
    *p++ = '-';
    p = put_digits(p, static_cast<unsigned>(ymd.day()), 2);
    *p++ = 'T';
    p = put_digits(p, sod / 3600, 2);
    *p++ = ':';
    p = put_digits(p, sod / 60 % 60, 2);
    *p++ = ':';
    put_digits(p, sod % 60, 2);
}

constexpr std::size_t kSecondChars = 19;

}  // namespace

void append_iso8601(std::string& out, std::int64_t ns, int decimals, bool utc) {
    // Second and fraction without a product that could overflow near the int64 limits.
    std::int64_t frac_ns = ns % kNsPerSec;
    const std::int64_t sec = ns / kNsPerSec - (frac_ns < 0 ? 1 : 0);
    if (frac_ns < 0) frac_ns += kNsPerSec;  // [0, 1e9)

    // At 1 kHz the text up to the second repeats a thousand times: each thread keeps the last
    // two (a line with time and time_tai formats two seconds 37 s apart).
    struct Cached {
        std::int64_t sec = std::numeric_limits<std::int64_t>::min();  // no second is this
        char text[kSecondChars];
    };
    thread_local Cached cache[2];
    thread_local unsigned replace = 0;
    Cached* hit = cache[0].sec == sec ? &cache[0] : cache[1].sec == sec ? &cache[1] : nullptr;
    if (hit == nullptr) {
        hit = &cache[replace];
        replace ^= 1;
        write_second(hit->text, sec);
        hit->sec = sec;
    }
    char buf[kSecondChars + 11];
    char* p = std::copy(hit->text, hit->text + kSecondChars, buf);
    if (decimals > 0) {
        if (decimals > 9) decimals = 9;
        std::int64_t frac = frac_ns;
        for (int i = decimals; i < 9; ++i) frac /= 10;
        *p++ = '.';
        p = put_digits(p, frac, decimals);
    }
    if (utc) *p++ = 'Z';
    out.append(buf, p);
}

std::string iso8601(std::int64_t ns, int decimals, bool utc) {
    std::string out;
    append_iso8601(out, ns, decimals, utc);
    return out;
}

}  // namespace imud::ipc
