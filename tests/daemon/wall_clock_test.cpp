// WallClock on a fake pair of clocks: a realtime step changes the mapping of the samples after
// it and not of those before; slews are followed; t_ns itself is never changed.
#include "daemon/wall_clock.hpp"

#include <deque>

#include <gtest/gtest.h>

namespace imud {
namespace {

constexpr std::int64_t kMs = 1'000'000, kS = 1'000'000'000;

// The test sets the monotonic time and realtime − monotonic; `glitches` are extra monotonic
// values handed out first (to widen a bracket as a preemption would).
struct FakeClocks {
    std::int64_t mono = 1000 * kS;
    std::int64_t offset = 1'798'000'000 * kS;  // realtime − monotonic
    std::int64_t tai = 0;
    std::deque<std::int64_t> glitches;

    WallClock::Source source() {
        return {[this] {
                    if (glitches.empty()) return mono;
                    const std::int64_t g = glitches.front();
                    glitches.pop_front();
                    return g;
                },
                [this] { return mono + offset; }, [this] { return tai; }};
    }
};

TEST(WallClock, UnknownUntilTheFirstRead) {
    FakeClocks f;
    WallClock c(f.source());
    EXPECT_EQ(c.realtime_ns(f.mono), 0);
    c.refresh();
    EXPECT_EQ(c.realtime_ns(f.mono + 5 * kMs), f.mono + 5 * kMs + f.offset);
    EXPECT_EQ(c.realtime_ns(f.mono - 3600 * kS), f.mono - 3600 * kS + f.offset);  // older too
}

TEST(WallClock, AChangeWithinAReadsOwnUncertaintyIsNotFollowed) {
    FakeClocks f;
    WallClock c(f.source());
    c.refresh();  // exact: a bracket of width 0
    const std::int64_t exact = f.offset;
    f.mono += 100 * kMs;
    f.offset += 3'000;  // 3 µs of slew...
    // ...seen through a bracket 20 µs wide (a preempted read; wide, but not so wide that the
    // clock reads again):
    f.glitches.push_back(f.mono - 10'000);
    f.glitches.push_back(f.mono + 10'000);
    c.refresh();
    EXPECT_EQ(c.realtime_ns(f.mono), f.mono + exact);  // within ±10 µs: the read's noise
    f.mono += 100 * kMs;
    c.refresh();  // a precise read sees the same 3 µs: followed
    EXPECT_EQ(c.realtime_ns(f.mono), f.mono + exact + 3'000);
    EXPECT_EQ(c.steps(), 0u);
}

TEST(WallClock, AStepMapsTheSamplesAfterItAndLeavesThoseBefore) {
    FakeClocks f;
    WallClock c(f.source());
    c.refresh();
    const std::int64_t read1 = f.mono, before = f.offset;
    f.mono += 10 * kMs;
    f.offset += 5 * kS;  // someone ran date -s: +5 s between two reads
    const std::int64_t read2 = f.mono;
    c.refresh();
    EXPECT_EQ(c.steps(), 1u);

    // Before the earlier read: the old mapping, as it was published then.
    const std::int64_t t_old = read1 - 2 * kMs;
    EXPECT_EQ(c.realtime_ns(t_old), t_old + before);
    // After the read that saw the step: the new one.
    const std::int64_t t_new = read2 + 1 * kMs;
    EXPECT_EQ(c.realtime_ns(t_new), t_new + before + 5 * kS);
    // In between, the step is dated halfway.
    const std::int64_t mid = read1 + (read2 - read1) / 2;
    EXPECT_EQ(c.realtime_ns(mid - 1), mid - 1 + before);
    EXPECT_EQ(c.realtime_ns(mid), mid + before + 5 * kS);

    // The wall clock jumps by 5 s, but a sample 1 ms after another is 1 ms later on each side
    // of the step: the mapping is t_ns plus an offset, t_ns itself is untouched.
    EXPECT_EQ(c.realtime_ns(t_new + kMs) - c.realtime_ns(t_new), kMs);
    EXPECT_EQ(c.realtime_ns(t_old + kMs) - c.realtime_ns(t_old), kMs);

    // A step back (the clock corrected to an earlier time) works the same way.
    f.mono += 10 * kMs;
    f.offset -= 3 * kS;
    c.refresh();
    EXPECT_EQ(c.steps(), 2u);
    EXPECT_EQ(c.realtime_ns(f.mono), f.mono + before + 2 * kS);
    EXPECT_EQ(c.realtime_ns(t_new), t_new + before + 5 * kS);  // still the mapping of its time
    EXPECT_EQ(c.realtime_ns(t_old), t_old + before);
}

TEST(WallClock, ASlewIsFollowedNotTakenForAStep) {
    FakeClocks f;
    WallClock c(f.source());
    c.refresh();
    const std::int64_t start = f.offset;
    // NTP's fastest slew, 0.5 ms/s, read every 100 ms, for 20 s: 10 ms in all.
    for (int i = 0; i < 200; ++i) {
        f.mono += 100 * kMs;
        f.offset += 50'000;
        c.refresh();
    }
    EXPECT_EQ(c.steps(), 0u);
    EXPECT_EQ(f.offset - start, 10 * kMs);
    EXPECT_EQ(c.realtime_ns(f.mono), f.mono + f.offset);
    // Just under the step threshold between two reads is still a slew; just over, a step.
    f.mono += kMs;
    f.offset += WallClock::kStepNs;
    c.refresh();
    EXPECT_EQ(c.steps(), 0u);
    f.mono += kMs;
    f.offset += WallClock::kStepNs + 1;
    c.refresh();
    EXPECT_EQ(c.steps(), 1u);
}

TEST(WallClock, KeepsAShortHistoryOfSteps) {
    FakeClocks f;
    WallClock c(f.source());
    c.refresh();
    std::vector<std::pair<std::int64_t, std::int64_t>> sample_offsets;  // (t_ns, offset then)
    for (std::size_t i = 0; i < WallClock::kHistory + 3; ++i) {
        sample_offsets.emplace_back(f.mono + 100 * kMs, f.offset);  // before the next step
        f.mono += kS;
        f.offset += kS;
        c.refresh();
    }
    EXPECT_EQ(c.steps(), WallClock::kHistory + 3);
    // The last kHistory - 1 intervals are remembered exactly.
    for (std::size_t i = sample_offsets.size() - (WallClock::kHistory - 1);
         i < sample_offsets.size(); ++i) {
        const auto [t, offset] = sample_offsets[i];
        EXPECT_EQ(c.realtime_ns(t), t + offset) << i;
    }
    // Older ones fall back to the oldest offset kept: still a time, never 0.
    const auto [t0, offset0] = sample_offsets.front();
    EXPECT_GT(c.realtime_ns(t0), t0 + offset0);
}

TEST(WallClock, AWideBracketIsReadAgain) {
    FakeClocks f;
    WallClock c(f.source());
    // First try: mono1 = now, mono2 = now + 1 s (preempted between the reads): its midpoint
    // would put the offset 0.5 s off. The second try is tight.
    f.glitches = {f.mono, f.mono + kS};
    c.refresh();
    EXPECT_EQ(c.realtime_ns(f.mono), f.mono + f.offset);
}

TEST(WallClock, TaiOffsetOnlyWhenTheKernelKnowsIt) {
    FakeClocks f;
    WallClock c(f.source());
    c.refresh();
    EXPECT_EQ(c.tai_offset_s(), 0);
    f.tai = 37;
    c.refresh();
    EXPECT_EQ(c.tai_offset_s(), 37);

    WallClock::Source no_tai = f.source();
    no_tai.tai_offset_s = nullptr;
    WallClock d(no_tai);
    d.refresh();
    EXPECT_EQ(d.tai_offset_s(), 0);
}

TEST(WallClock, SystemClocksAgreeWithTheSystem) {
    WallClock c;  // the real CLOCK_MONOTONIC and CLOCK_REALTIME
    c.refresh();
    timespec m{}, r{};
    clock_gettime(CLOCK_MONOTONIC, &m);
    clock_gettime(CLOCK_REALTIME, &r);
    const std::int64_t mono = m.tv_sec * kS + m.tv_nsec, real = r.tv_sec * kS + r.tv_nsec;
    EXPECT_NEAR(static_cast<double>(c.realtime_ns(mono) - real), 0.0, 5e6);  // 5 ms
    const std::int64_t tai = c.tai_offset_s();
    EXPECT_TRUE(tai == 0 || (tai >= 10 && tai < 100)) << tai;  // 37 s since 2017
}

}  // namespace
}  // namespace imud
