// imuctl selftest's judgement (tools/imuctl/selftest_report.*) on synthetic captures whose
// truth is known: white noise of a given density, a host clock running 100 ppm fast against
// the device with delivery jitter, samples missing from the seq run, and the PASS / FAIL /
// SKIP lines each check gives.
#include "tools/imuctl/selftest_report.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tools/imuctl/commands.hpp"

namespace imuctl {
namespace {

constexpr double kD2R = std::numbers::pi / 180.0;
constexpr double kUg = 1e-6 * 9.80665;

// `seconds` at `rate` of white noise (densities in deg/s/√Hz and µg/√Hz), the host receiving
// each sample 0..5 ms late on a clock that runs `host_ppm` fast; temperature 30 °C + `drift`.
SelftestCapture synthetic(double rate, double seconds, double gyro_nd, double accel_nd,
                          double host_ppm = 0, double drift_c = 0) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n01;
    std::uniform_real_distribution<double> late(0, 5e-3);
    SelftestCapture c;
    c.seconds = seconds;
    const auto n = static_cast<std::size_t>(rate * seconds);
    const double gs = gyro_nd * kD2R * std::sqrt(rate), as = accel_nd * kUg * std::sqrt(rate);
    for (std::size_t i = 0; i < n; ++i) {
        imud::Sample s;
        s.seq = i;
        const double t = static_cast<double>(i) / rate;
        s.t_ns = static_cast<std::int64_t>(t * 1e9) + 1'000'000'000;
        for (std::size_t a = 0; a < 3; ++a) {
            s.gyr[a] = 0.01 + gs * n01(rng);
            s.acc[a] = (a == 2 ? 9.80665 : 0) + as * n01(rng);
        }
        s.temp_c = 30 + drift_c * t / seconds;
        s.valid = imud::kHasGyr | imud::kHasAcc | imud::kHasTemp;
        c.samples.push_back(s);
        c.host_ns.push_back(
            static_cast<std::int64_t>((t * (1 + host_ppm * 1e-6) + late(rng)) * 1e9));
    }
    return c;
}

SelftestDevice mpu9250() {
    SelftestDevice d;
    d.name = "/dev/i2c-1";
    d.driver = "i2c";
    d.model = "mpu9250";
    d.uri = "i2c:/dev/i2c-1?chip=mpu9250";
    d.rate_hz = 200;
    return d;
}

SelftestChip no_chip_test() {
    SelftestChip c;
    c.not_run = "?SELFTEST: x: this device has no chip self-test";
    return c;
}

TEST(SelftestReport, FiguresRecoverTheTruth) {
    const auto cap = synthetic(200, 20, 0.01, 300, 100);
    const auto f = selftest_figures(cap, 200);
    EXPECT_EQ(f.n, 4000u);
    for (std::size_t a = 0; a < 3; ++a) {
        // 4000 samples: the relative standard error of the estimate is about 1.4 %.
        EXPECT_NEAR(f.gyro_nd[a] / (0.01 * kD2R), 1, 0.06) << a;
        EXPECT_NEAR(f.accel_nd[a] / (300 * kUg), 1, 0.06) << a;
        ASSERT_EQ(f.allan_noise.size(), 3u);
        EXPECT_NEAR(f.allan_noise[a].arw / (0.01 * kD2R), 1, 0.2) << a;
    }
    // The host's clock runs 100 ppm fast: it sees the device 100 ppm slow.
    EXPECT_NEAR(f.rate_ppm, -100, 5);
    EXPECT_NEAR(f.stamp_rate_hz, 200, 1e-3);
    EXPECT_EQ(f.seq_gaps, 0u);
    EXPECT_TRUE(f.has_temp);
    EXPECT_NEAR(f.temp_mean_c, 30, 1e-6);
}

TEST(SelftestReport, MissingSamplesAreGapsNotARateError) {
    auto cap = synthetic(200, 10, 0.01, 300);
    cap.samples.erase(cap.samples.begin() + 500, cap.samples.begin() + 510);
    cap.host_ns.erase(cap.host_ns.begin() + 500, cap.host_ns.begin() + 510);
    const auto f = selftest_figures(cap, 200);
    EXPECT_EQ(f.seq_gaps, 10u);
    EXPECT_NEAR(f.rate_ppm, 0, 20);
}

TEST(SelftestReport, TooShortIsRefused) {
    EXPECT_THROW(selftest_figures(synthetic(200, 1, 0.01, 300), 200), Failure);
}

std::vector<SelftestLine::Kind> kinds(const std::vector<SelftestLine>& l) {
    std::vector<SelftestLine::Kind> k;
    for (const auto& x : l) k.push_back(x.kind);
    return k;
}

TEST(SelftestReport, LinesJudgeEachCheck) {
    using K = SelftestLine::Kind;
    const auto good = selftest_figures(synthetic(200, 10, 0.012, 250), 200);
    auto l = selftest_lines(mpu9250(), no_chip_test(), good);
    ASSERT_EQ(l.size(), 6u);
    EXPECT_EQ(kinds(l), (std::vector<K>{K::skip, K::pass, K::pass, K::pass, K::pass, K::pass}));
    EXPECT_NE(l[0].text.find("not available"), std::string::npos);
    EXPECT_NE(l[1].text.find("limit 0.03: 3 × the typical 0.01, MPU-9250 product spec"),
              std::string::npos)
        << l[1].text;

    // 4 × the typical gyro noise, a 2 % slow clock, a dropped sample, a FIFO overflow, 3 °C.
    auto bad_dev = mpu9250();
    bad_dev.dropped = 1;
    bad_dev.grown["fifo_overflows"] = 2;
    bad_dev.grown["mag_readings"] = 500;  // not a loss
    const auto bad = selftest_figures(synthetic(200, 10, 0.04, 250, 20000, 3), 200);
    l = selftest_lines(bad_dev, no_chip_test(), bad);
    EXPECT_EQ(kinds(l), (std::vector<K>{K::skip, K::fail, K::pass, K::fail, K::fail, K::fail}));
    EXPECT_NE(l[4].text.find("fifo_overflows +2"), std::string::npos) << l[4].text;
    EXPECT_EQ(l[4].text.find("mag_readings"), std::string::npos) << l[4].text;

    // An unknown model: the figures, not judged.
    auto other = mpu9250();
    other.model = "bno055";
    l = selftest_lines(other, no_chip_test(), good);
    EXPECT_EQ(l[1].kind, K::skip);
    EXPECT_NE(l[1].text.find("no datasheet figure"), std::string::npos);
}

TEST(SelftestReport, ChipSelfTestLine) {
    using K = SelftestLine::Kind;
    const auto f = selftest_figures(synthetic(200, 5, 0.01, 300), 200);
    SelftestChip chip;
    chip.reply = nlohmann::json{
        {"class", "SELFTEST"},
        {"chip", "mpu9250"},
        {"method", "AN-MPU-6500A-02"},
        {"passed", false},
        {"checks",
         {{{"name", "gyro_x"}, {"value", 0.9}, {"low", 0.5}, {"unit", "ratio"}, {"passed", true}},
          {{"name", "accel_z"},
           {"value", 1.7},
           {"low", 0.5},
           {"high", 1.5},
           {"unit", "ratio"},
           {"passed", false}}}}};
    auto l = selftest_lines(mpu9250(), chip, f);
    EXPECT_EQ(l[0].kind, K::fail);
    EXPECT_NE(l[0].text.find("outside the datasheet limits: accel_z"), std::string::npos)
        << l[0].text;
    const std::string md = selftest_markdown(mpu9250(), chip, {}, f, l, "", "no --out");
    EXPECT_NE(md.find("**FAIL**"), std::string::npos);
    EXPECT_LT(md.find("- FAIL chip self-test"), md.find("## Chip self-test"));
    EXPECT_NE(md.find("| accel_z | 1.7 | 0.5 | 1.5 | ratio | FAIL |"), std::string::npos) << md;
    EXPECT_NE(md.find("| gyro_x | 0.9 | 0.5 | — | ratio | pass |"), std::string::npos) << md;

    chip.reply->at("passed") = true;
    EXPECT_EQ(selftest_lines(mpu9250(), chip, f)[0].kind, K::pass);
    SelftestChip refused;
    refused.not_run = "permission denied: SELFTEST needs root";
    refused.refused = true;
    EXPECT_EQ(selftest_lines(mpu9250(), refused, f)[0].kind, K::fail);
}

}  // namespace
}  // namespace imuctl
