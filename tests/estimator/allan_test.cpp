// est::allan_deviation and allan_noise_terms on synthetic noise of known density (issue 16:
// "Allan deviation of synthetic white noise + random walk recovers both within 10 %").
#include "estimator/allan.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace {

using imud::est::AllanPoint;

/// White rate noise of density arw [rad/s/√Hz] plus a rate random walk of density rrw
/// [rad/s/√s], sampled every dt seconds, plus a constant bias.
std::vector<double> synth_rate(std::size_t n, double dt, double arw, double rrw, unsigned seed,
                               double bias = 0.01) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> v(n);
    double walk = 0;
    const double white_sd = arw / std::sqrt(dt), step_sd = rrw * std::sqrt(dt);
    for (auto& x : v) {
        walk += step_sd * g(rng);
        x = bias + walk + white_sd * g(rng);
    }
    return v;
}

/// Least-squares slope of ln σ over ln τ across the whole curve.
double overall_slope(const std::vector<AllanPoint>& c) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& p : c) {
        const double x = std::log(p.tau_s), y = std::log(p.adev);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double n = static_cast<double>(c.size());
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(Allan, CurveIsLogSpacedFromOneSampleToANinth) {
    const auto rate = synth_rate(9000, 0.01, 1e-3, 0, 1);
    const auto c = imud::est::allan_deviation(rate, 0.01);
    ASSERT_FALSE(c.empty());
    EXPECT_EQ(c.front().m, 1u);
    EXPECT_NEAR(c.front().tau_s, 0.01, 1e-12);
    EXPECT_LE(c.back().m, 1000u);
    EXPECT_GE(c.back().m, 790u);  // 10^2.9 rounds to 794, the last of 10 per decade <= 1000
    for (std::size_t i = 1; i < c.size(); ++i) EXPECT_GT(c[i].m, c[i - 1].m);
    EXPECT_GE(c.size(), 25u);  // 3 decades, the low ones thinned by integer rounding
}

TEST(Allan, WhiteNoiseHasSlopeMinusHalfAndGivesArwWithoutRrw) {
    constexpr double kArw = 2e-3, kDt = 0.01;  // rad/s/√Hz (6.9 deg/√h), 100 Hz
    for (unsigned seed : {1u, 2u, 3u}) {
        const auto c = imud::est::allan_deviation(synth_rate(200000, kDt, kArw, 0, seed), kDt);
        ASSERT_FALSE(c.empty());
        EXPECT_NEAR(overall_slope(c), -0.5, 0.05) << "seed " << seed;
        const auto t = imud::est::allan_noise_terms(c);
        EXPECT_NEAR(t.arw, kArw, 0.1 * kArw) << "seed " << seed;
        EXPECT_GE(t.arw_points, 10u);
        EXPECT_TRUE(std::isnan(t.rrw)) << "seed " << seed << ": K " << t.rrw << " claimed";
        EXPECT_EQ(t.rrw_points, 0u);
        // The curve still falls at its end: the minimum is only an upper bound on B.
        EXPECT_TRUE(t.bias_is_upper_bound);
    }
}

TEST(Allan, WhiteNoisePlusRateRandomWalkRecoversBothWithin10Percent) {
    // τ where the two lines cross: √3·N/K = 1.7 s, so both have over a decade to themselves.
    constexpr double kArw = 2e-3, kRrw = 2e-3, kDt = 0.01;
    for (unsigned seed : {1u, 2u, 3u, 4u}) {
        const auto c = imud::est::allan_deviation(synth_rate(1000000, kDt, kArw, kRrw, seed), kDt);
        const auto t = imud::est::allan_noise_terms(c);
        EXPECT_NEAR(t.arw, kArw, 0.1 * kArw) << "seed " << seed;
        EXPECT_NEAR(t.rrw, kRrw, 0.1 * kRrw) << "seed " << seed;
        EXPECT_GE(t.rrw_points, 3u);
        // The minimum lies between the lines, near the crossing: an interior point.
        EXPECT_FALSE(t.bias_is_upper_bound);
        EXPECT_GT(t.bias_tau_s, 0.3);
        EXPECT_LT(t.bias_tau_s, 10.0);
    }
}

TEST(Allan, ShortInputGivesNoCurve) {
    EXPECT_TRUE(imud::est::allan_deviation(synth_rate(100, 0.01, 1e-3, 0, 1), 0.01).empty());
    EXPECT_TRUE(imud::est::allan_deviation(synth_rate(1000, 0.01, 1e-3, 0, 1), 0.0).empty());
    const auto t = imud::est::allan_noise_terms({});
    EXPECT_TRUE(std::isnan(t.arw) && std::isnan(t.bias_instability) && std::isnan(t.rrw));
}

std::vector<std::int64_t> stamps(std::size_t n, std::int64_t dt_ns) {
    std::vector<std::int64_t> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = 1000 + static_cast<std::int64_t>(i) * dt_ns;
    return t;
}

TEST(Allan, SampleIntervalFromRegularAndJitteredStamps) {
    auto t = stamps(1000, 3500000);
    auto r = imud::est::fixed_sample_interval(t);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_NEAR(r.dt_s, 0.0035, 1e-12);
    // ±10 % jitter on every stamp is still a fixed rate.
    for (std::size_t i = 0; i < t.size(); ++i) t[i] += (i % 2 == 0 ? 1 : -1) * 150000;
    r = imud::est::fixed_sample_interval(t);
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_NEAR(r.dt_s, 0.0035, 0.0004);
}

TEST(Allan, SampleIntervalRefusesShortGappedIrregularOrUnordered) {
    auto r = imud::est::fixed_sample_interval(stamps(100, 10000000));
    EXPECT_NE(r.error.find("too short: 100 samples"), std::string::npos) << r.error;
    EXPECT_EQ(r.dt_s, 0);

    auto t = stamps(1000, 10000000);
    for (std::size_t i = 500; i < t.size(); ++i) t[i] += 100000000;  // a 0.1 s gap
    r = imud::est::fixed_sample_interval(t);
    EXPECT_NE(r.error.find("gap"), std::string::npos) << r.error;

    t = stamps(1000, 10000000);
    for (std::size_t i = 0; i < t.size(); ++i)
        t[i] = static_cast<std::int64_t>(i) * 10000000 + (i % 3 == 0 ? 4000000 : 0);
    r = imud::est::fixed_sample_interval(t);
    EXPECT_NE(r.error.find("too irregular"), std::string::npos) << r.error;

    t = stamps(1000, 10000000);
    t[10] = t[9];
    r = imud::est::fixed_sample_interval(t);
    EXPECT_NE(r.error.find("do not increase"), std::string::npos) << r.error;
}

}  // namespace
