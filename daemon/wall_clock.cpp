#include "daemon/wall_clock.hpp"

#include <time.h>

#include <cstdlib>
#include <limits>

namespace imud {
namespace {

std::int64_t clock_now_ns(clockid_t id) {
    timespec ts{};
    clock_gettime(id, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// CLOCK_TAI is CLOCK_REALTIME plus the kernel's TAI offset (equal to it while the offset is
// unset). Read through the vDSO: adjtimex(2) would do too, but the unit's ProtectClock=
// filters it.
std::int64_t kernel_tai_offset_s() {
    const std::int64_t d = clock_now_ns(CLOCK_TAI) - clock_now_ns(CLOCK_REALTIME);
    return (d + (d >= 0 ? 500'000'000 : -500'000'000)) / 1'000'000'000;  // whole seconds
}

// A bracket wider than this was interrupted (a read takes ~50 ns): try again for a better one.
constexpr std::int64_t kGoodBracketNs = 20'000;
constexpr int kMaxTries = 3;

}  // namespace

WallClock::Source WallClock::system_source() {
    return {[] { return clock_now_ns(CLOCK_MONOTONIC); },
            [] { return clock_now_ns(CLOCK_REALTIME); }, kernel_tai_offset_s};
}

WallClock::WallClock(Source source) : src_(std::move(source)) {}

std::int64_t WallClock::read_offset(std::int64_t& at_mono_ns, std::int64_t& width_ns) const {
    std::int64_t best_width = std::numeric_limits<std::int64_t>::max(), offset = 0;
    for (int i = 0; i < kMaxTries && best_width > kGoodBracketNs; ++i) {
        const std::int64_t m1 = src_.monotonic_ns();
        const std::int64_t real = src_.realtime_ns();
        const std::int64_t m2 = src_.monotonic_ns();
        if (m2 - m1 >= best_width) continue;
        best_width = m2 - m1;
        at_mono_ns = m1 + best_width / 2;  // the realtime read happened about then
        offset = real - at_mono_ns;
    }
    width_ns = best_width;
    return offset;
}

void WallClock::refresh() {
    std::int64_t mono = 0, width = 0;
    const std::int64_t offset = read_offset(mono, width);
    tai_offset_s_ = src_.tai_offset_s ? src_.tai_offset_s() : 0;
    if (spans_.empty()) {
        spans_.push_back({std::numeric_limits<std::int64_t>::min(), offset});
    } else if (std::llabs(offset - spans_.back().offset_ns) > kStepNs) {
        // Somewhere since the last read: halfway is the smallest worst-case error.
        const std::int64_t from = last_read_mono_ns_ + (mono - last_read_mono_ns_) / 2;
        if (spans_.size() == kHistory) spans_.erase(spans_.begin());
        spans_.push_back({from, offset});
        ++steps_;
    } else if (std::llabs(offset - spans_.back().offset_ns) > width / 2) {
        // A slew: follow it. A change within this read's own uncertainty (half its bracket)
        // is the read's noise, and following it would make the times of consecutive samples
        // jitter against their t_ns.
        spans_.back().offset_ns = offset;
    }
    last_read_mono_ns_ = mono;
}

std::int64_t WallClock::realtime_ns(std::int64_t t_ns) const {
    if (spans_.empty()) return 0;
    for (auto it = spans_.rbegin(); it != spans_.rend(); ++it)
        if (t_ns >= it->from_mono_ns) return t_ns + it->offset_ns;
    return t_ns + spans_.front().offset_ns;  // before every step kept
}

}  // namespace imud
