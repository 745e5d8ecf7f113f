// imuctl allan as a user runs it: the real binary on generated still logs of known noise.
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "devices/log_csv.hpp"
#include "tests/offline/imuctl_runner.hpp"

namespace {

using offline_test::run_imuctl;
using offline_test::slurp;
using offline_test::TempDir;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kArw = 2e-3;   // rad/s/√Hz on every gyro axis
constexpr double kRrwZ = 2e-2;  // rad/s/√s on gyro z only: lines cross at √3·N/K = 0.17 s

/// A still sensor at 100 Hz (t_ns from `t0_ns`, step `dt_ns(k)`): white gyro noise on every
/// axis, a rate random walk added on z, white accelerometer noise around 1 g.
template <class Dt>
void write_still_log(const std::string& path, std::size_t n, Dt dt_ns, unsigned seed = 7) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    constexpr double kDt = 0.01;
    std::ofstream f(path, std::ios::binary);
    imud::ImuLogWriter w(f);
    std::int64_t t = 5000000000;
    double walk = 0;
    for (std::size_t k = 0; k < n; ++k) {
        imud::Sample s;
        s.seq = k;
        s.t_ns = t;
        t += dt_ns(k);
        walk += kRrwZ * std::sqrt(kDt) * g(rng);
        for (int a = 0; a < 3; ++a) s.gyr[a] = 0.01 + kArw / std::sqrt(kDt) * g(rng);
        s.gyr[2] += walk;
        s.acc = {0.02 * g(rng), 0.02 * g(rng), 9.81 + 0.02 * g(rng)};
        s.valid = imud::kHasGyr | imud::kHasAcc;
        w.write(s);
    }
}

std::int64_t fixed_10ms(std::size_t) { return 10000000; }

struct AllanTest : ::testing::Test {
    TempDir dir;
    std::string log = dir.file("still.csv");
    void SetUp() override { write_still_log(log, 60000, fixed_10ms); }
};

TEST_F(AllanTest, JsonRecoversTheNoiseTermsInSiAndDatasheetUnits) {
    const auto r = run_imuctl({"--json", "allan", log});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["samples"], 60000);
    EXPECT_NEAR(j["dt_s"].get<double>(), 0.01, 1e-12);
    for (const char* a : {"x", "y", "z"}) {
        const auto& x = j["axes"][a];
        EXPECT_NEAR(x["n_si"].get<double>(), kArw, 0.1 * kArw) << a;
        // deg/√h = rad/√s · (180/π) · √3600
        EXPECT_NEAR(x["n"].get<double>(), x["n_si"].get<double>() * kRadToDeg * 60, 1e-9) << a;
        EXPECT_NEAR(x["b"].get<double>(), x["b_si"].get<double>() * kRadToDeg * 3600, 1e-6) << a;
    }
    EXPECT_TRUE(j["axes"]["x"]["k_si"].is_null());
    EXPECT_TRUE(j["axes"]["x"]["b_upper_bound"].get<bool>());
    EXPECT_NEAR(j["axes"]["z"]["k_si"].get<double>(), kRrwZ, 0.2 * kRrwZ);
    EXPECT_FALSE(j["axes"]["z"]["b_upper_bound"].get<bool>());
}

TEST_F(AllanTest, TextHasOneLinePerAxisAndCsvTheCurve) {
    const std::string csv = dir.file("curve.csv");
    const auto r = run_imuctl({"allan", log, "--csv", csv});
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* a : {"\nx ", "\ny ", "\nz "}) EXPECT_NE(r.out.find(a), std::string::npos);
    EXPECT_NE(r.out.find("deg/sqrt(h)"), std::string::npos) << r.out;
    std::istringstream in(slurp(csv));
    imud::CsvReader reader(in, "curve");
    ASSERT_EQ(reader.columns(),
              (std::vector<std::string>{"tau_s", "adev_x_deg_s", "adev_y_deg_s", "adev_z_deg_s"}));
    std::vector<double> row;
    ASSERT_TRUE(reader.next(row));
    EXPECT_NEAR(row[0], 0.01, 1e-12);
    // One sample of white noise: σ(dt) = N/√dt, here in deg/s.
    EXPECT_NEAR(row[1], kArw / std::sqrt(0.01) * kRadToDeg, 0.05 * kArw / 0.1 * kRadToDeg);
    std::size_t rows = 1;
    double last_tau = row[0];
    while (reader.next(row)) {
        EXPECT_GT(row[0], last_tau);
        last_tau = row[0];
        ++rows;
    }
    EXPECT_GE(rows, 30u);
    EXPECT_LE(last_tau, 600.0 / 9 + 1e-9);
}

TEST_F(AllanTest, AxisAndSensorSelectTheColumns) {
    const std::string csv = dir.file("acc.csv");
    const auto r = run_imuctl({"allan", log, "--sensor", "acc", "--axis", "y", "--csv", csv});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(csv).substr(0, slurp(csv).find('\n')), "tau_s,adev_y_m_s2");
    EXPECT_EQ(r.out.find("\nx "), std::string::npos);
    EXPECT_NE(r.out.find("m/s/sqrt(h)"), std::string::npos);
    EXPECT_EQ(run_imuctl({"allan", log, "--axis", "w"}).code, 2);
}

TEST_F(AllanTest, FromToPickASegment) {
    const auto r = run_imuctl({"--json", "allan", log, "--from", "105", "--to", "205"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["samples"].get<double>(), 10001, 1);
}

TEST_F(AllanTest, PlotWritesAPng) {
    const std::string png = dir.file("allan.png");
    const auto r = run_imuctl({"allan", log, "--plot", png, "--plot-script", IMUD_ALLAN_PLOT_PATH});
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string bytes = slurp(png);
    ASSERT_GT(bytes.size(), 1000u);
    EXPECT_EQ(bytes.substr(1, 3), "PNG");
    EXPECT_FALSE(std::ifstream(png + ".curve.csv").good());  // the temporary curve is removed
}

TEST(ImuctlAllan, RefusesShortGappedAndIrregularLogs) {
    TempDir dir;
    const std::string p = dir.file("bad.csv");
    write_still_log(p, 100, fixed_10ms);
    auto r = run_imuctl({"allan", p});
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("too short: 100 samples"), std::string::npos) << r.err;

    write_still_log(p, 5000, [](std::size_t k) -> std::int64_t {
        return k == 2500 ? 1000000000 : 10000000;  // one second missing
    });
    r = run_imuctl({"allan", p});
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("a gap of 1"), std::string::npos) << r.err;

    write_still_log(p, 5000, [](std::size_t k) -> std::int64_t {
        return k % 4 == 0 ? 17000000 : 8000000;  // alternating intervals, not one rate
    });
    r = run_imuctl({"allan", p});
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("too irregular"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;

    EXPECT_EQ(run_imuctl({"allan", dir.file("missing.csv")}).code, 3);
}

}  // namespace
