// The ISO 8601 formatter of the per-sample "time" fields, checked against fixed dates and
// against the C library's gmtime_r over random instants of the whole int64 ns range.
#include <time.h>

#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "ipc/iso_time.hpp"

namespace imud::ipc {
namespace {

TEST(IsoTime, FixedDates) {
    EXPECT_EQ(iso8601(0, 6, true), "1970-01-01T00:00:00.000000Z");
    EXPECT_EQ(iso8601(1'798'218'603'123'456'789, 6, true), "2026-12-25T17:10:03.123456Z");
    EXPECT_EQ(iso8601(1'798'218'603'123'456'789, 3, true), "2026-12-25T17:10:03.123Z");
    EXPECT_EQ(iso8601(1'798'218'603'123'456'789, 9, false), "2026-12-25T17:10:03.123456789");
    EXPECT_EQ(iso8601(1'798'218'603'999'999'999, 0, true), "2026-12-25T17:10:03Z");
    // 2024-02-29 (leap day) 23:59:59.9999999, and the next day.
    EXPECT_EQ(iso8601(1'709'251'199'999'999'900, 6, true), "2024-02-29T23:59:59.999999Z");
    EXPECT_EQ(iso8601(1'709'251'200'000'000'000, 6, true), "2024-03-01T00:00:00.000000Z");
    EXPECT_EQ(iso8601(951'782'400'000'000'000, 3, true), "2000-02-29T00:00:00.000Z");
}

TEST(IsoTime, BeforeTheEpochTruncatesTowardsThePast) {
    EXPECT_EQ(iso8601(-1, 6, true), "1969-12-31T23:59:59.999999Z");
    EXPECT_EQ(iso8601(-1'000'000'000, 3, true), "1969-12-31T23:59:59.000Z");
    EXPECT_EQ(iso8601(-1'000'000'001, 3, true), "1969-12-31T23:59:58.999Z");
}

TEST(IsoTime, ExtremesStayFourDigitYears) {
    EXPECT_EQ(iso8601(std::numeric_limits<std::int64_t>::max(), 9, true),
              "2262-04-11T23:47:16.854775807Z");
    EXPECT_EQ(iso8601(std::numeric_limits<std::int64_t>::min(), 9, true),
              "1677-09-21T00:12:43.145224192Z");
}

// The text gmtime_r gives for ns, with six decimals (and a prefix, to see that it appends).
std::string reference(std::int64_t ns) {
    std::int64_t s = ns / 1'000'000'000, frac = ns % 1'000'000'000;
    if (frac < 0) {
        --s;
        frac += 1'000'000'000;
    }
    const time_t t = static_cast<time_t>(s);
    tm u{};
    if (gmtime_r(&t, &u) == nullptr) return "gmtime failed";
    char want[64];
    std::snprintf(want, sizeof want, "x%04d-%02d-%02dT%02d:%02d:%02d.%06lld", u.tm_year + 1900,
                  u.tm_mon + 1, u.tm_mday, u.tm_hour, u.tm_min, u.tm_sec,
                  static_cast<long long>(frac / 1000));
    return want;
}

TEST(IsoTime, AppendsAndAgreesWithGmtime) {
    std::mt19937_64 rng(12);
    std::uniform_int_distribution<std::int64_t> any(std::numeric_limits<std::int64_t>::min(),
                                                    std::numeric_limits<std::int64_t>::max());
    for (int i = 0; i < 20000; ++i) {
        const std::int64_t ns = any(rng);
        std::string got = "x";
        append_iso8601(got, ns, 6, false);
        ASSERT_EQ(got, reference(ns)) << ns;
    }
}

TEST(IsoTime, SuccessiveSamplesAcrossSecondsAndDays) {
    // A 300 Hz stream over midnight, interleaved with a second stream 37 s ahead (as time and
    // time_tai are): the text kept from the last second must never be stale.
    const std::int64_t start = 1'798'243'199'000'000'000;  // 2026-12-25T23:59:59Z
    for (std::int64_t ns = start; ns < start + 3'000'000'000; ns += 3'333'333) {
        for (std::int64_t t : {ns, ns + 37'000'000'000}) {
            std::string got = "x";
            append_iso8601(got, t, 6, false);
            ASSERT_EQ(got, reference(t)) << t;
        }
    }
    EXPECT_EQ(iso8601(start + 1'000'000'000, 0, true), "2026-12-26T00:00:00Z");
}

}  // namespace
}  // namespace imud::ipc
