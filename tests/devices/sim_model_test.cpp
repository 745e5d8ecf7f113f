#include "devices/sim/sim_model.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "devices/uri.hpp"

namespace imud {
namespace {

using Quat = std::array<double, 4>;

Quat conj(const Quat& q) { return {q[0], -q[1], -q[2], -q[3]}; }
Quat mul(const Quat& a, const Quat& b) {
    return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Vec3d rotate(const Quat& q, const Vec3d& v) {
    const Quat r = mul(mul(q, Quat{0, v[0], v[1], v[2]}), conj(q));
    return {r[1], r[2], r[3]};
}

struct Stats {
    double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& x) {
    double m = 0;
    for (double v : x) m += v;
    m /= static_cast<double>(x.size());
    double s = 0;
    for (double v : x) s += (v - m) * (v - m);
    return {m, std::sqrt(s / static_cast<double>(x.size() - 1))};
}

SimConfig quiet_still() {
    SimConfig c;
    c.profile = "still";
    c.temp_rise_c = 0;
    c.bias_instability = 0;
    return c;
}

bool same(const Sample& a, const Sample& b) {
    return a.seq == b.seq && a.t_ns == b.t_ns && a.gyr == b.gyr && a.acc == b.acc &&
           a.mag == b.mag && a.valid == b.valid &&
           std::memcmp(&a.temp_c, &b.temp_c, sizeof(double)) == 0;
}

TEST(SimModel, SameSeedGivesTheSameStream) {
    SimConfig c;
    c.seed = 42;
    c.mag_disturbance = true;
    SimModel a(c), b(c);
    for (int i = 0; i < 50000; ++i) {
        const Sample sa = a.next(), sb = b.next();
        ASSERT_TRUE(same(sa, sb)) << "sample " << i;
        ASSERT_EQ(a.truth().quat_wxyz, b.truth().quat_wxyz);
    }
}

TEST(SimModel, DifferentSeedGivesADifferentStream) {
    SimConfig c1, c2;
    c2.seed = c1.seed + 1;
    SimModel a(c1), b(c2);
    int differing = 0;
    for (int i = 0; i < 1000; ++i) differing += a.next().gyr != b.next().gyr;
    EXPECT_EQ(differing, 1000);
    EXPECT_NE(a.truth().quat_wxyz, b.truth().quat_wxyz);  // different heading too
}

TEST(SimModel, NoiseAtRestMatchesTheConfiguredDensities) {
    const SimConfig c = quiet_still();
    SimModel m(c);
    constexpr int kN = 40000;  // 40 s at 1 kHz → 4000 mag samples
    std::vector<double> g[3], a[3], mg[3];
    for (int i = 0; i < kN; ++i) {
        const Sample s = m.next();
        for (int j = 0; j < 3; ++j) {
            g[j].push_back(s.gyr[j]);
            a[j].push_back(s.acc[j]);
            if (s.has(kHasMag)) mg[j].push_back(s.mag[j]);
        }
    }
    // The sample SD of n normal draws has relative SD 1/√(2n): 0.35 % for 40000, 1.1 % for
    // 4000. A 5 % bound is > 4 sigma for the mag and > 14 sigma for gyro/acc.
    const double gyr_sd = c.gyro_noise_density * std::sqrt(c.rate_hz);
    const double acc_sd = c.accel_noise_density * std::sqrt(c.rate_hz);
    for (int j = 0; j < 3; ++j) {
        const Stats gs = stats(g[j]), as = stats(a[j]), ms = stats(mg[j]);
        EXPECT_NEAR(gs.sd / gyr_sd, 1.0, 0.05) << "gyro axis " << j;
        EXPECT_NEAR(as.sd / acc_sd, 1.0, 0.05) << "acc axis " << j;
        EXPECT_NEAR(ms.sd / c.mag_noise_ut, 1.0, 0.05) << "mag axis " << j;
        // At rest the mean gyro is the bias (within 5 standard errors).
        EXPECT_NEAR(gs.mean, c.bias_rad_s[j], 5 * gyr_sd / std::sqrt(kN)) << "gyro axis " << j;
    }
}

TEST(SimModel, AtRestAccAndMagAreGravityAndEarthFieldRotated) {
    SimConfig c = quiet_still();
    c.seed = 9;
    SimModel m(c);
    double gnorm = 0, mnorm = 0;
    int nm = 0;
    for (int i = 0; i < 5000; ++i) {
        const Sample s = m.next();
        Vec3d f{};
        for (int j = 0; j < 3; ++j) f[j] = s.acc[j] - c.accel_bias_m_s2[j];
        const Vec3d up = rotate(m.truth().quat_wxyz, f);  // into ENU
        const double tol = 6 * c.accel_noise_density * std::sqrt(c.rate_hz);
        EXPECT_NEAR(up[0], 0, tol);
        EXPECT_NEAR(up[1], 0, tol);
        EXPECT_NEAR(up[2], kStandardGravity, tol);
        gnorm += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        if (s.has(kHasMag)) {
            const Vec3d b = rotate(m.truth().quat_wxyz, s.mag);
            EXPECT_NEAR(b[0], 0, 2.0);  // no declination
            EXPECT_NEAR(b[1], c.mag_field_ut * std::cos(c.mag_dip_deg * kDegToRad), 2.0);
            EXPECT_NEAR(b[2], -c.mag_field_ut * std::sin(c.mag_dip_deg * kDegToRad), 2.0);
            mnorm += std::sqrt(s.mag[0] * s.mag[0] + s.mag[1] * s.mag[1] + s.mag[2] * s.mag[2]);
            ++nm;
        }
    }
    EXPECT_NEAR(gnorm / 5000, kStandardGravity, 0.01);
    EXPECT_NEAR(mnorm / nm, c.mag_field_ut, 0.1);
}

TEST(SimModel, BiasFollowsTemperature) {
    SimConfig c = quiet_still();
    c.rate_hz = 200;
    c.temp_rise_c = 10;
    c.temp_slope_c_per_s = 0.1;  // τ = 100 s
    SimModel m(c);
    const int per_window = 10 * 200;
    std::vector<double> first[3], last[3];
    double temp_first = 0, temp_last = 0;
    const int n = 400 * 200;
    for (int i = 0; i < n; ++i) {
        const Sample s = m.next();
        const SimTruth& t = m.truth();
        for (int j = 0; j < 3; ++j)
            ASSERT_NEAR(
                t.bias_rad_s[j],
                c.bias_rad_s[j] + c.bias_temp_coeff_rad_s_per_c[j] * (t.temp_c - c.temp_start_c),
                1e-15);
        ASSERT_NEAR(s.temp_c, t.temp_c, 6 * c.temp_noise_c);
        for (int j = 0; j < 3; ++j) {
            if (i < per_window) first[j].push_back(s.gyr[j]);
            if (i >= n - per_window) last[j].push_back(s.gyr[j]);
        }
        if (i < per_window) temp_first += t.temp_c / per_window;
        if (i >= n - per_window) temp_last += t.temp_c / per_window;
    }
    EXPECT_GT(temp_last - temp_first, 9.0);  // warmed up by ~ rise·(e^-0.05 − e^-4)
    const double se = c.gyro_noise_density * std::sqrt(c.rate_hz) / std::sqrt(per_window);
    for (int j = 0; j < 3; ++j) {
        const double measured = stats(last[j]).mean - stats(first[j]).mean;
        EXPECT_NEAR(measured, c.bias_temp_coeff_rad_s_per_c[j] * (temp_last - temp_first), 6 * se)
            << "axis " << j;
    }
}

TEST(SimModel, BiasInstabilityWandersWithTheConfiguredSpread) {
    SimConfig c = quiet_still();
    c.rate_hz = 100;
    c.bias_instability = 0.003 * kDegToRad;
    c.bias_corr_time_s = 1;  // short, so 2000 s hold many independent values
    SimModel m(c);
    std::vector<double> dev;
    for (int i = 0; i < 200000; ++i) {
        m.next();
        if (i % 100 == 0) dev.push_back(m.truth().bias_rad_s[0] - c.bias_rad_s[0]);
    }
    // 2000 draws, about 1000 effectively independent: SD within 15 %.
    EXPECT_NEAR(stats(dev).sd / c.bias_instability, 1.0, 0.15);
}

TEST(SimModel, TruthQuaternionAgreesWithTruthRateAndGyro) {
    SimConfig c;
    c.profile = "motion";
    c.seed = 3;
    SimModel m(c);
    Sample prev = m.next();
    Quat q_prev = m.truth().quat_wxyz;
    double max_rate = 0;
    const double gyr_sd = c.gyro_noise_density * std::sqrt(c.rate_hz);
    for (int i = 0; i < 60000; ++i) {
        const Sample s = m.next();
        const SimTruth& t = m.truth();
        const double dt = static_cast<double>(s.t_ns - prev.t_ns) * 1e-9;
        // Rotation vector of q_prev* ⊗ q, divided by dt, is the rate held over the step.
        Quat d = mul(conj(q_prev), t.quat_wxyz);
        if (d[0] < 0) d = {-d[0], -d[1], -d[2], -d[3]};
        const double vn = std::sqrt(d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
        const double angle = 2 * std::atan2(vn, d[0]);
        for (int j = 0; j < 3; ++j) {
            const double w = vn > 0 ? d[j + 1] / vn * angle / dt : 0.0;
            ASSERT_NEAR(w, t.rate_rad_s[j], 1e-7) << "sample " << i;
            ASSERT_NEAR(s.gyr[j] - t.bias_rad_s[j], t.rate_rad_s[j], 6 * gyr_sd) << "sample " << i;
        }
        max_rate = std::max(max_rate, std::fabs(t.rate_rad_s[0]));
        EXPECT_FALSE(t.at_rest);
        q_prev = t.quat_wxyz;
        prev = s;
    }
    EXPECT_GT(max_rate, 10 * kDegToRad);  // it really moved
}

TEST(SimModel, TurnsAreAboutTheVerticalAndRestsDoNotRotate) {
    SimConfig c;
    c.profile = "turns";
    c.rate_hz = 100;
    SimModel m(c);
    int rest = 0, turning = 0;
    for (int i = 0; i < 100 * 600; ++i) {
        m.next();
        const SimTruth& t = m.truth();
        const Vec3d w_enu = rotate(t.quat_wxyz, t.rate_rad_s);
        ASSERT_NEAR(w_enu[0], 0, 1e-12);
        ASSERT_NEAR(w_enu[1], 0, 1e-12);
        ASSERT_LE(std::fabs(w_enu[2]), 5 * kDegToRad + 1e-12);
        if (t.at_rest) {
            ++rest;
            ASSERT_EQ(t.rate_rad_s, (Vec3d{0, 0, 0}));
        } else if (std::fabs(w_enu[2]) > 0.4 * kDegToRad) {
            ++turning;
        }
    }
    EXPECT_GT(rest, 100 * 10);     // starts with 10..30 s of rest
    EXPECT_GT(turning, 100 * 10);  // and turns in 10 minutes
}

TEST(SimModel, MixedProfileHasRestsTurnsAndMotion) {
    SimConfig c;
    c.rate_hz = 50;
    c.seed = 5;
    SimModel m(c);
    int rest = 0, tilted_rotation = 0, lin = 0;
    for (int i = 0; i < 50 * 1800; ++i) {
        m.next();
        const SimTruth& t = m.truth();
        rest += t.at_rest;
        const Vec3d w_enu = rotate(t.quat_wxyz, t.rate_rad_s);
        tilted_rotation += std::hypot(w_enu[0], w_enu[1]) > 5 * kDegToRad;
        lin += std::fabs(t.lin_acc_m_s2[0]) > 0.1;
    }
    EXPECT_GT(rest, 50 * 60);
    EXPECT_GT(tilted_rotation, 50);
    EXPECT_GT(lin, 50);
}

TEST(SimModel, MagOnlyAtMagRate) {
    for (const double mag_rate : {100.0, 30.0, 1000.0}) {
        SimConfig c;
        c.mag_rate_hz = mag_rate;
        SimModel m(c);
        int mags = 0;
        std::int64_t last_mag_t = -1;
        for (int i = 0; i < 10000; ++i) {
            const Sample s = m.next();
            if (!s.has(kHasMag)) continue;
            ++mags;
            if (last_mag_t >= 0) {
                // Spacing is the mag period rounded to the gyro sample grid.
                EXPECT_NEAR(static_cast<double>(s.t_ns - last_mag_t), 1e9 / mag_rate, 1e6 + 1)
                    << mag_rate;
            }
            last_mag_t = s.t_ns;
        }
        EXPECT_NEAR(mags, 10 * mag_rate, 1.0) << mag_rate;
    }
    SimConfig c;
    c.has_mag = false;
    SimModel m(c);
    for (int i = 0; i < 1000; ++i) ASSERT_FALSE(m.next().has(kHasMag));
}

TEST(SimModel, Rate8000HasExactSpacing) {
    SimConfig c;
    c.rate_hz = 8000;
    SimModel m(c);
    int in_first_second = 0;
    for (std::int64_t k = 0; k < 3 * 8000; ++k) {
        const Sample s = m.next();
        ASSERT_EQ(s.t_ns, k * 125000);
        ASSERT_EQ(s.seq, static_cast<std::uint64_t>(k));
        in_first_second += s.t_ns < 1'000'000'000;
    }
    EXPECT_EQ(in_first_second, 8000);
}

TEST(SimModel, SetRateKeepsTimeGoing) {
    SimConfig c;
    c.rate_hz = 100;
    SimModel m(c);
    for (int i = 0; i < 10; ++i) m.next();
    m.set_rate(400);
    EXPECT_EQ(m.next().t_ns, 9 * 10'000'000 + 2'500'000);
    EXPECT_EQ(m.next().t_ns, 9 * 10'000'000 + 5'000'000);
    EXPECT_THROW(m.set_rate(9000), std::invalid_argument);
    EXPECT_THROW(m.set_profile("dance"), std::invalid_argument);
}

TEST(SimModel, DisturbanceAddsFieldOnlyWhenEnabled) {
    for (const bool on : {false, true}) {
        SimConfig c = quiet_still();
        c.mag_disturbance = on;
        c.rate_hz = 100;
        c.mag_rate_hz = 100;
        SimModel m(c);
        int disturbed = 0, off_norm = 0;
        for (int i = 0; i < 100 * 200; ++i) {
            const Sample s = m.next();
            disturbed += m.truth().mag_disturbed;
            const double n =
                std::sqrt(s.mag[0] * s.mag[0] + s.mag[1] * s.mag[1] + s.mag[2] * s.mag[2]);
            off_norm += std::fabs(n - c.mag_field_ut) > 5;
        }
        if (on) {
            EXPECT_GT(disturbed, 100 * 5);  // at least one 5..15 s event in 200 s
            EXPECT_GT(off_norm, 100);
        } else {
            EXPECT_EQ(disturbed, 0);
            EXPECT_EQ(off_norm, 0);
        }
    }
}

TEST(SimConfig, FromUriConvertsDegreesAndChecksKeys) {
    const auto c = SimConfig::from_uri(
        DeviceUri::parse("sim:?rate=250&seed=7&bias=1,-2,0.5&profile=still&mag=0"));
    EXPECT_DOUBLE_EQ(c.rate_hz, 250);
    EXPECT_EQ(c.seed, 7u);
    EXPECT_NEAR(c.bias_rad_s[1], -2 * kDegToRad, 1e-15);
    EXPECT_EQ(c.profile, "still");
    EXPECT_FALSE(c.has_mag);
    auto err = [](const std::string& text) {
        try {
            SimConfig::from_uri(DeviceUri::parse(text));
        } catch (const UriError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(err("sim:?rate=abc").find("rate: expected a number, got 'abc'"), std::string::npos);
    EXPECT_NE(err("sim:?rate=0").find("rate: 0 is out of range [1, 8000]"), std::string::npos);
    EXPECT_NE(err("sim:?bias=1,2").find("bias: expected three numbers"), std::string::npos);
    EXPECT_NE(err("sim:?profile=dance")
                  .find("profile: expected still, turns, mixed, motion, faces, poses or tumble"),
              std::string::npos);
    EXPECT_NE(err("sim:?rat=5").find("unknown key 'rat'"), std::string::npos);
    EXPECT_NE(err("sim:/dev/x").find("sim takes no path"), std::string::npos);
    EXPECT_NE(err("sim:?temp_rise=5&temp_slope=-1").find("same sign"), std::string::npos);
}

}  // namespace
}  // namespace imud

namespace imud {
namespace {

// profile=faces: each of the six faces up in turn, still for face_time; the accelerometer
// shows the configured scale and offset on the axis that is up.
TEST(SimModel, FacesProfileShowsSixStillFaces) {
    SimConfig c;
    c.rate_hz = 100;
    c.profile = "faces";
    c.face_time_s = 2;
    c.accel_noise_density = 0;
    c.accel_scale = {1.02, 0.97, 1.01};
    c.accel_bias_m_s2 = {0.1, -0.2, 0.3};
    SimModel m(c);
    std::vector<Vec3d> still_acc;  // one reading from the middle of each face's rest
    for (int k = 0; k < 6 * 350 && still_acc.size() < 6; ++k) {
        const Sample s = m.next();
        const double t = static_cast<double>(s.t_ns) * 1e-9;
        const double cycle = std::fmod(t, 3.5);  // 2 s still + 1.5 s turning
        if (m.truth().at_rest && cycle > 0.95 && cycle < 1.05 &&
            (still_acc.empty() || t > 3.5 * static_cast<double>(still_acc.size())))
            still_acc.push_back(s.acc);
    }
    ASSERT_EQ(still_acc.size(), 6u);
    const int axis[6] = {2, 2, 0, 0, 1, 1};
    const double sign[6] = {1, -1, 1, -1, 1, -1};
    for (int f = 0; f < 6; ++f) {
        const int a = axis[f];
        // The start is tilted by about 2°: cos 2° of g, so 0.01 m/s² of slack.
        EXPECT_NEAR(still_acc[f][a],
                    sign[f] * c.accel_scale[a] * kStandardGravity + c.accel_bias_m_s2[a],
                    0.02 * kStandardGravity)
            << "face " << f;
        EXPECT_GT(sign[f] * (still_acc[f][a] - c.accel_bias_m_s2[a]),
                  0.99 * kStandardGravity * c.accel_scale[a] - 0.1);
    }
}

TEST(SimModel, MagHardIronAndScaleAreApplied) {
    SimConfig c;
    c.profile = "still";
    c.mag_noise_ut = 0;
    SimModel plain(c);
    c.mag_hard_iron_ut = {10, -20, 5};
    c.mag_scale = {1.1, 1, 0.9};
    SimModel biased(c);
    for (int k = 0; k < 20; ++k) {
        const Sample a = plain.next(), b = biased.next();
        if (!a.has(kHasMag)) continue;
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(b.mag[i], c.mag_scale[i] * a.mag[i] + c.mag_hard_iron_ut[i], 1e-9);
    }
}

TEST(SimConfig, CalibrationTruthKeys) {
    const SimConfig c = SimConfig::from_uri(DeviceUri::parse(
        "sim:?profile=faces&face_time=3&accel_scale=1.01,0.99,1&accel_bias=0.1,0,-0.1&"
        "mag_hard=5,6,7&mag_scale=1,1.05,1"));
    EXPECT_EQ(c.profile, "faces");
    EXPECT_DOUBLE_EQ(c.face_time_s, 3);
    EXPECT_DOUBLE_EQ(c.accel_scale[0], 1.01);
    EXPECT_DOUBLE_EQ(c.accel_bias_m_s2[2], -0.1);
    EXPECT_DOUBLE_EQ(c.mag_hard_iron_ut[1], 6);
    EXPECT_DOUBLE_EQ(c.mag_scale[1], 1.05);
    EXPECT_THROW(SimConfig::from_uri(DeviceUri::parse("sim:?accel_scale=0,1,1")), UriError);
    EXPECT_NO_THROW(SimConfig::from_uri(DeviceUri::parse("sim:?profile=tumble")));
}

}  // namespace
}  // namespace imud
