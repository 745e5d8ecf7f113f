// Merging the readings of separate iio:devices (hid-sensor-hub: accel_3d, gyro_3d, magn_3d).
#include <gtest/gtest.h>

#include "devices/iio/iio_merge.hpp"

namespace imud::iio {
namespace {

Reading acc(std::int64_t t, double x) {
    Reading r;
    r.t_ns = t;
    r.has_ts = true;
    r.valid = kHasAcc;
    r.acc = {x, 0, 0};
    return r;
}
Reading gyr(std::int64_t t, double x) {
    Reading r = acc(t, 0);
    r.valid = kHasGyr;
    r.acc = {};
    r.gyr = {x, 0, 0};
    return r;
}
Reading mag(std::int64_t t, double x) {
    Reading r = acc(t, 0);
    r.valid = kHasMag;
    r.acc = {};
    r.mag = {x, 0, 0};
    return r;
}

constexpr std::int64_t kMs = 1'000'000;

TEST(Merger, OneDeviceIsPassedThrough) {
    Merger m({kHasAcc | kHasGyr | kHasTemp}, 100 * kMs);
    std::vector<Sample> out;
    Reading r = acc(5, 1);
    r.valid |= kHasGyr;
    m.push(0, r, out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].t_ns, 5);
    EXPECT_EQ(out[0].valid, kHasAcc | kHasGyr);
    EXPECT_TRUE(std::isnan(out[0].temp_c));
}

TEST(Merger, GyroLeadsAndTakesTheNearestAccel) {
    Merger m({kHasAcc, kHasGyr}, 30 * kMs);
    EXPECT_EQ(m.lead(), 1u);
    std::vector<Sample> out;
    for (int k = 0; k < 5; ++k) m.push(0, acc(k * 10 * kMs + 1 * kMs, k), out);  // read ahead
    EXPECT_TRUE(out.empty());
    for (int k = 0; k < 5; ++k) m.push(1, gyr(k * 10 * kMs, 100 + k), out);
    ASSERT_EQ(out.size(), 4u);  // the last one waits for its partners
    m.flush(out);
    ASSERT_EQ(out.size(), 5u);
    for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(out[k].t_ns, k * 10 * kMs);
        EXPECT_EQ(out[k].valid, kHasAcc | kHasGyr);
        EXPECT_EQ(out[k].acc[0], k) << k;
        EXPECT_EQ(out[k].gyr[0], 100 + k);
    }
    // An accelerometer that stopped: beyond hold_ns the sample has the gyro alone.
    m.push(1, gyr(200 * kMs, 7), out);
    m.flush(out);
    ASSERT_EQ(out.size(), 6u);
    EXPECT_EQ(out[5].valid, kHasGyr);
}

// The accelerometer's reading of an instant is read after the gyro's (separate fds, and
// hid-sensor-hub's reports of one burst arrive a few ms apart): held one lead reading, the
// Sample still gets its own accelerometer reading, not the one of the period before.
TEST(Merger, APartnerReadAfterTheLeadStillPairs) {
    Merger m({kHasAcc, kHasGyr}, 60 * kMs);
    std::vector<Sample> out;
    for (int k = 0; k < 20; ++k) {
        m.push(1, gyr(k * 20 * kMs, k), out);
        m.push(0, acc(k * 20 * kMs + 9 * kMs, k), out);  // 0.45 of a period behind
    }
    m.flush(out);
    ASSERT_EQ(out.size(), 20u);
    for (int k = 0; k < 20; ++k) EXPECT_EQ(out[k].acc[0], out[k].gyr[0]) << k;
}

// Stamps that jitter by up to 0.4 of a period around a steady offset of 0.3: the offset is
// learned, so every reading finds its partner though many lie nearer the neighbour's time.
TEST(Merger, ASteadyOffsetUnderJitterIsLearned) {
    Merger m({kHasAcc, kHasGyr}, 60 * kMs);
    std::vector<Sample> out;
    std::uint32_t seed = 7;
    auto jitter = [&] {  // uniform in [-8, 8] ms
        seed = seed * 1664525u + 1013904223u;
        return static_cast<std::int64_t>(seed >> 8) % (16 * kMs + 1) - 8 * kMs;
    };
    int nearer_the_neighbour = 0;
    for (int k = 0; k < 200; ++k) {
        const std::int64_t t = k * 20 * kMs, ta = t + 6 * kMs + jitter();
        nearer_the_neighbour += std::llabs(ta - t) > std::llabs(ta - (t + 20 * kMs));
        m.push(1, gyr(t, k), out);
        m.push(0, acc(ta, k), out);
    }
    m.flush(out);
    ASSERT_EQ(out.size(), 200u);
    EXPECT_GT(nearer_the_neighbour, 10);  // the plain nearest-time rule would mis-pair these
    int wrong = 0;
    for (std::size_t k = 20; k < out.size(); ++k) wrong += out[k].acc[0] != out[k].gyr[0];
    EXPECT_EQ(wrong, 0);
}

TEST(Merger, MagnetometerGoesOnceToTheNearestSample) {
    Merger m({kHasAcc, kHasGyr, kHasMag}, 30 * kMs);
    std::vector<Sample> out;
    m.push(2, mag(26 * kMs, 42), out);  // nearer to 30 ms than to 20 ms
    for (int k = 0; k < 5; ++k) {
        m.push(0, acc(k * 10 * kMs, k), out);
        m.push(1, gyr(k * 10 * kMs, k), out);
    }
    m.flush(out);
    ASSERT_EQ(out.size(), 5u);
    int with_mag = 0;
    for (const auto& s : out) {
        if (!s.has(kHasMag)) continue;
        ++with_mag;
        EXPECT_EQ(s.t_ns, 30 * kMs);
        EXPECT_EQ(s.mag[0], 42);
    }
    EXPECT_EQ(with_mag, 1);
    EXPECT_EQ(m.mag_dropped(), 0u);
}

TEST(Merger, TwoCompassReadingsForOneSampleKeepTheLater) {
    Merger m({kHasGyr | kHasAcc, kHasMag}, 30 * kMs);
    std::vector<Sample> out;
    m.push(1, mag(1 * kMs, 1), out);
    m.push(1, mag(2 * kMs, 2), out);
    m.push(
        0,
        [] {
            Reading r = gyr(0, 0);
            r.valid |= kHasAcc;
            return r;
        }(),
        out);
    m.flush(out);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].mag[0], 2);
    EXPECT_EQ(m.mag_dropped(), 1u);
}

}  // namespace
}  // namespace imud::iio
