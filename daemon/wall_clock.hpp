// Wall-clock time of CLOCK_MONOTONIC instants. Samples carry t_ns on CLOCK_MONOTONIC, which
// never jumps; clients want to line them up with a camera or a GNSS log, so each also gets the
// CLOCK_REALTIME of its own instant. The offset realtime − monotonic is read regularly and kept
// with a short history: a step of the realtime clock (date -s, an NTP client's first sync)
// changes the mapping of the samples after it and leaves those before it alone; a slew (NTP's
// gradual correction, at most 0.5 ms/s) is tracked as it goes.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace imud {

class WallClock {
public:
    /// Where the clocks are read: the system's by default, a fake one in tests.
    struct Source {
        std::function<std::int64_t()> monotonic_ns;  ///< CLOCK_MONOTONIC [ns]
        std::function<std::int64_t()> realtime_ns;   ///< CLOCK_REALTIME [ns since the epoch]
        /// TAI − UTC [s] as the kernel knows it, 0 = unknown (may be empty: never known).
        std::function<std::int64_t()> tai_offset_s;
    };
    /// The system's clocks; the TAI offset is CLOCK_TAI − CLOCK_REALTIME (the kernel's offset,
    /// adjtimex(2)'s `tai`, set by chrony or ntpd from a leap-second table; 0 until then).
    static Source system_source();

    /// An offset change larger than this between two reads is a step, not a slew [ns].
    static constexpr std::int64_t kStepNs = 1'000'000;
    /// Offsets kept: older samples (a late sample from before several steps) map with the
    /// oldest kept.
    static constexpr std::size_t kHistory = 8;

    explicit WallClock(Source source = system_source());

    /// Reads the clocks (a few clock_gettime calls, no syscall on Linux' vDSO). Call it
    /// regularly (the daemon: once per estimator batch) and before mapping the samples it
    /// should cover. A step seen here is dated halfway between this read and the previous one.
    void refresh();

    /// CLOCK_REALTIME at the CLOCK_MONOTONIC instant t_ns [ns], with the offset in force then;
    /// 0 (unknown) before the first refresh(). Cheap: a look-up in the (short) history.
    std::int64_t realtime_ns(std::int64_t t_ns) const;
    /// TAI − UTC [s] at the last refresh(); 0 = unknown.
    std::int64_t tai_offset_s() const { return tai_offset_s_; }
    /// Steps seen since the start.
    std::uint64_t steps() const { return steps_; }

private:
    struct Span {
        std::int64_t from_mono_ns;  // the offset holds for t_ns >= this
        std::int64_t offset_ns;     // realtime − monotonic
    };
    // One bracketed read (mono, real, mono): the offset, and the monotonic instant it is of.
    // Also its width (the uncertainty of the midpoint is half of it).
    std::int64_t read_offset(std::int64_t& at_mono_ns, std::int64_t& width_ns) const;

    Source src_;
    std::vector<Span> spans_;  // oldest first; a step appends one
    std::int64_t last_read_mono_ns_ = 0;
    std::int64_t tai_offset_s_ = 0;
    std::uint64_t steps_ = 0;
};

}  // namespace imud
