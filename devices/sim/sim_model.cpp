// The simulator's physics. Order of random draws is fixed per sample so that a seed fully
// determines the stream; the trajectory has its own generator so noise settings don't move it.
#include "devices/sim/sim_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace imud {
namespace {

using Quat = std::array<double, 4>;  // w, x, y, z

Quat mul(const Quat& a, const Quat& b) {
    return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
            a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
            a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
            a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Quat normalized(const Quat& q) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

/// exp of the rotation vector ½·ω·dt as a unit quaternion: a rotation by |ω|·dt about ω.
Quat rotation_quat(const Vec3d& w, double dt) {
    const double n = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double half = 0.5 * n * dt;
    if (n * dt < 1e-12) return {1.0, 0.5 * w[0] * dt, 0.5 * w[1] * dt, 0.5 * w[2] * dt};
    const double s = std::sin(half) / n;
    return {std::cos(half), w[0] * s, w[1] * s, w[2] * s};
}

/// q ⊗ v ⊗ q*: a sensor-frame vector in ENU when q is sensor → ENU.
Vec3d rotate(const Quat& q, const Vec3d& v) {
    const Quat p{0, v[0], v[1], v[2]};
    const Quat r = mul(mul(q, p), Quat{q[0], -q[1], -q[2], -q[3]});
    return {r[1], r[2], r[3]};
}

Vec3d rotate_inv(const Quat& q, const Vec3d& v) {
    return rotate(Quat{q[0], -q[1], -q[2], -q[3]}, v);
}

Quat from_euler_zyx(double yaw, double pitch, double roll) {
    const Quat qz{std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
    const Quat qy{std::cos(pitch / 2), 0, std::sin(pitch / 2), 0};
    const Quat qx{std::cos(roll / 2), std::sin(roll / 2), 0, 0};
    return mul(mul(qz, qy), qx);
}

double uniform(std::mt19937_64& g, double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(g);
}

// A period that is a whole number of nanoseconds, or 0.
std::int64_t integral_period_ns(double rate_hz) {
    const double p = 1e9 / rate_hz;
    return p == std::floor(p) ? static_cast<std::int64_t>(p) : 0;
}

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kForever = 1e15;      // [s], a rest that never ends ("still")
constexpr double kFaceTurnTime = 1.5;  // [s], profile faces: from one face to the next

// Profile faces: the sensor axis that points up, in turn.
// Profile poses: the same, then six corners of the cube (55° from the faces, 70° or more
// from each other), up in turn.
constexpr double kCorner = 0.5773502691896258;  // 1/√3
constexpr std::array<Vec3d, 12> kFaceUps{{{0, 0, 1},
                                          {0, 0, -1},
                                          {1, 0, 0},
                                          {-1, 0, 0},
                                          {0, 1, 0},
                                          {0, -1, 0},
                                          {kCorner, kCorner, kCorner},
                                          {-kCorner, -kCorner, kCorner},
                                          {kCorner, -kCorner, -kCorner},
                                          {-kCorner, kCorner, -kCorner},
                                          {kCorner, -kCorner, kCorner},
                                          {-kCorner, kCorner, kCorner}}};

Vec3d cross3(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm3(const Vec3d& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

void SimConfig::validate() const {
    auto need = [](bool ok, const std::string& what) {
        if (!ok) throw std::invalid_argument("sim: " + what);
    };
    need(rate_hz >= 1 && rate_hz <= 8000, "rate_hz must be in [1, 8000]");
    need(batch_ms >= 1 && batch_ms <= 1000, "batch_ms must be in [1, 1000]");
    need(profile == "still" || profile == "turns" || profile == "mixed" || profile == "motion" ||
             profile == "faces" || profile == "poses" || profile == "tumble",
         "profile must be still, turns, mixed, motion, faces, poses or tumble, got '" + profile +
             "'");
    need(face_time_s >= 0.5, "face_time_s must be >= 0.5");
    for (int i = 0; i < 3; ++i)
        need(std::isfinite(accel_cross[i]) && std::fabs(accel_cross[i]) < 0.5,
             "cross-axis terms must be in (-0.5, 0.5)");
    for (int i = 0; i < 3; ++i)
        need(accel_scale[i] > 0.1 && accel_scale[i] < 10 && mag_scale[i] > 0.1 &&
                 mag_scale[i] < 10 && std::isfinite(mag_hard_iron_ut[i]),
             "scale factors must be in (0.1, 10), the hard iron finite");
    need(!has_mag || (mag_rate_hz >= 0.1 && mag_rate_hz <= 8000),
         "mag_rate_hz must be in [0.1, 8000]");
    need(std::isfinite(temp_start_c) && std::isfinite(temp_rise_c) &&
             std::isfinite(temp_slope_c_per_s),
         "temperature parameters must be finite");
    need(temp_rise_c == 0 || temp_slope_c_per_s == 0 || temp_rise_c / temp_slope_c_per_s > 0,
         "temp_rise_c and temp_slope_c_per_s must have the same sign");
    need(gyro_noise_density >= 0 && accel_noise_density >= 0 && mag_noise_ut >= 0 &&
             temp_noise_c >= 0 && bias_instability >= 0,
         "noise levels must be >= 0");
    need(bias_corr_time_s > 0, "bias_corr_time_s must be > 0");
    need(mag_field_ut >= 0 && std::isfinite(mag_dip_deg), "bad Earth field");
    for (int i = 0; i < 3; ++i)
        need(std::isfinite(bias_rad_s[i]) && std::isfinite(bias_temp_coeff_rad_s_per_c[i]) &&
                 std::isfinite(accel_bias_m_s2[i]),
             "biases must be finite");
}

SimModel::SimModel(const SimConfig& config)
    : cfg_(config),
      path_rng_(config.seed * 0x9E3779B97F4A7C15ull + 1),
      noise_rng_(config.seed * 0x9E3779B97F4A7C15ull + 2),
      dist_rng_(config.seed * 0x9E3779B97F4A7C15ull + 3) {
    cfg_.validate();
    update_periods();
    // A sensor put down on a table: any heading, a slight tilt.
    const double yaw = uniform(path_rng_, 0, kTwoPi);
    const double pitch = 2 * kDegToRad * normal_(path_rng_);
    const double roll = 2 * kDegToRad * normal_(path_rng_);
    q_ = from_euler_zyx(yaw, pitch, roll);
    // Start with a rest so estimators can initialise, as with a real device on a desk.
    next_is_rest_ = true;
    start_segment(0);
    if (cfg_.profile != "still" && cfg_.profile != "motion" && cfg_.profile != "faces" &&
        cfg_.profile != "poses" && cfg_.profile != "tumble")
        seg_len_s_ = uniform(path_rng_, 10, 30);
    if (cfg_.mag_disturbance) schedule_disturbance(0);
    // The instability part starts in its stationary distribution, like a bias at power-on.
    for (auto& b : gm_bias_) b = cfg_.bias_instability * normal_(noise_rng_);

    truth_.quat_wxyz = q_;
    truth_.temp_c = cfg_.temp_start_c;
    for (int i = 0; i < 3; ++i) truth_.bias_rad_s[i] = cfg_.bias_rad_s[i] + gm_bias_[i];
}

void SimModel::start_segment(double t_s) {
    seg_start_s_ = t_s;
    const std::string& p = cfg_.profile;
    if (p == "tumble") {
        // Three incommensurate sines per axis: the attitude wanders over the whole sphere.
        seg_ = Segment::motion;
        seg_len_s_ = kForever;
        seg_ramp_s_ = 0;
        rate_sines_ = {{{{{1.0, 0.05, 0}, {0.3, 0.31, 1}}},
                        {{{0.8, 0.07, 2}, {0.3, 0.23, 0.5}}},
                        {{{0.6, 0.11, 4}, {0.2, 0.37, 3}}}}};
        acc_sines_ = {};
        return;
    }
    if (p == "faces" || p == "poses") {
        seg_ = next_is_rest_ ? Segment::rest : Segment::face_turn;
        next_is_rest_ = seg_ != Segment::rest;
        seg_ramp_s_ = 0;
        seg_len_s_ = seg_ == Segment::rest ? cfg_.face_time_s : kFaceTurnTime;
        if (seg_ == Segment::face_turn) start_face_turn();
        return;
    }
    if (p == "still") {
        seg_ = Segment::rest;
    } else if (p == "motion") {
        seg_ = Segment::motion;
    } else if (next_is_rest_) {
        seg_ = Segment::rest;
    } else if (p == "turns" || uniform(path_rng_, 0, 1) < 0.6) {
        seg_ = Segment::turn;
    } else {
        seg_ = Segment::motion;
    }
    next_is_rest_ = seg_ != Segment::rest;

    switch (seg_) {
        case Segment::rest:
            // Log-uniform: as many short pauses as long ones, 3 s to 2 min.
            seg_len_s_ = p == "still"
                             ? kForever
                             : std::exp(uniform(path_rng_, std::log(3.0), std::log(120.0)));
            seg_ramp_s_ = 0;
            break;
        case Segment::turn: {
            seg_len_s_ = uniform(path_rng_, 8, 40);
            seg_ramp_s_ = std::min(2.0, seg_len_s_ / 4);
            const double sign = uniform(path_rng_, 0, 1) < 0.5 ? -1.0 : 1.0;
            turn_rate_ = sign * uniform(path_rng_, 0.5, 5) * kDegToRad;
            break;
        }
        case Segment::face_turn: break;  // profile faces only, above
        case Segment::motion:
            seg_len_s_ = uniform(path_rng_, 3, 20);
            seg_ramp_s_ = std::min(0.5, seg_len_s_ / 4);
            for (auto& axis : rate_sines_)
                for (auto& s : axis)
                    s = {uniform(path_rng_, 5, 45) * kDegToRad, uniform(path_rng_, 0.1, 1.2),
                         uniform(path_rng_, 0, kTwoPi)};
            for (auto& s : acc_sines_)
                s = {uniform(path_rng_, 0.2, 2.0), uniform(path_rng_, 0.2, 1.5),
                     uniform(path_rng_, 0, kTwoPi)};
            break;
    }
}

void SimModel::schedule_disturbance(double t_s) {
    // The first magnet comes soon after switching on, later ones every 20..60 s.
    dist_start_s_ =
        t_s + (dist_len_s_ == 0 ? uniform(dist_rng_, 10, 30) : uniform(dist_rng_, 20, 60));
    dist_len_s_ = uniform(dist_rng_, 5, 15);
    const double amp = uniform(dist_rng_, 30, 150);
    Vec3d d{normal_(dist_rng_), normal_(dist_rng_), normal_(dist_rng_)};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (auto& x : d) x = amp * x / n;
    dist_vec_ut_ = d;
}

double SimModel::window(double t_s) const {
    if (seg_ == Segment::rest) return 0;
    const double u = t_s - seg_start_s_;
    const double r = seg_ramp_s_;
    if (u < r) return 0.5 * (1 - std::cos(std::numbers::pi * u / r));
    if (u > seg_len_s_ - r)
        return 0.5 * (1 - std::cos(std::numbers::pi * std::max(0.0, seg_len_s_ - u) / r));
    return 1;
}

// The next face up: q ⊗ r with r turning the next up axis u onto today's up direction v
// (both in the sensor frame), at a constant body rate over kFaceTurnTime.
void SimModel::start_face_turn() {
    face_ = (face_ + 1) % (cfg_.profile == "poses" ? 12 : 6);
    const Vec3d u = kFaceUps[static_cast<std::size_t>(face_)];
    const Vec3d v = rotate_inv(q_, Vec3d{0, 0, 1});
    Vec3d axis = cross3(u, v);
    const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    double angle = std::acos(std::clamp(dot, -1.0, 1.0));
    if (norm3(axis) < 0.1) {  // about 180°: any axis across u will do
        axis = cross3(u, std::fabs(u[0]) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0});
        angle = std::numbers::pi;
    }
    const double n = norm3(axis);
    for (int i = 0; i < 3; ++i) face_rate_[i] = axis[i] / n * angle / kFaceTurnTime;
}

Vec3d SimModel::body_rate(double t_s) const {
    Vec3d w{};
    if (seg_ == Segment::face_turn) return face_rate_;
    if (seg_ != Segment::motion) return w;
    const double u = t_s - seg_start_s_;
    const double win = window(t_s);
    for (int i = 0; i < 3; ++i)
        for (const auto& s : rate_sines_[i])
            w[i] += win * s.amp * std::sin(kTwoPi * s.freq_hz * u + s.phase);
    return w;
}

// The upper-triangular cross-axis sensitivity (xy, xz, yz) applied to the true force `f`;
// exactly 0 without it, so the default stream stays bit for bit the same.
double SimModel::cross_axis(int axis, const Vec3d& f) const {
    const Vec3d& k = cfg_.accel_cross;
    if (axis == 0) return k[0] * f[1] + k[1] * f[2];
    if (axis == 1) return k[2] * f[2];
    return 0;
}

Vec3d SimModel::world_lin_acc(double t_s) const {
    Vec3d a{};
    if (seg_ != Segment::motion) return a;
    const double u = t_s - seg_start_s_;
    const double win = window(t_s);
    for (int i = 0; i < 3; ++i) {
        const auto& s = acc_sines_[i];
        a[i] = win * s.amp * std::sin(kTwoPi * s.freq_hz * u + s.phase);
    }
    return a;
}

double SimModel::temperature(double t_s) const {
    if (cfg_.temp_rise_c == 0 || cfg_.temp_slope_c_per_s == 0) return cfg_.temp_start_c;
    const double tau = cfg_.temp_rise_c / cfg_.temp_slope_c_per_s;
    return cfg_.temp_start_c + cfg_.temp_rise_c * (1 - std::exp(-t_s / tau));
}

Vec3d SimModel::disturbance(double t_s) const {
    if (!cfg_.mag_disturbance || t_s < dist_start_s_ || t_s > dist_start_s_ + dist_len_s_)
        return {};
    // A magnet brought close and taken away again: a smooth bump.
    const double e = std::sin(std::numbers::pi * (t_s - dist_start_s_) / dist_len_s_);
    return {dist_vec_ut_[0] * e * e, dist_vec_ut_[1] * e * e, dist_vec_ut_[2] * e * e};
}

void SimModel::update_periods() {
    period_ns_ = integral_period_ns(cfg_.rate_hz);
    mag_period_ns_ = integral_period_ns(cfg_.mag_rate_hz);
}

std::int64_t SimModel::next_t_ns() const {
    if (period_ns_ != 0) return base_ns_ + static_cast<std::int64_t>(count_ - base_k_) * period_ns_;
    const auto steps = static_cast<long double>(count_ - base_k_);
    return base_ns_ + std::llround(steps * 1e9L / static_cast<long double>(cfg_.rate_hz));
}

Sample SimModel::next() {
    Sample s;
    s.seq = count_;
    s.t_ns = next_t_ns();
    const double t = static_cast<double>(s.t_ns) * 1e-9;
    const double dt = count_ == 0 ? 0.0 : t - prev_t_s_;
    prev_t_s_ = t;
    prev_t_ns_ = s.t_ns;
    ++count_;

    while (t >= seg_start_s_ + seg_len_s_) start_segment(seg_start_s_ + seg_len_s_);
    while (cfg_.mag_disturbance && t > dist_start_s_ + dist_len_s_)
        schedule_disturbance(dist_start_s_ + dist_len_s_);

    // True motion. A turn is about the vertical, so its sensor-frame rate depends on the attitude.
    Vec3d w = body_rate(t);
    if (seg_ == Segment::turn) w = rotate_inv(q_, Vec3d{0, 0, turn_rate_ * window(t)});
    q_ = normalized(mul(q_, rotation_quat(w, dt)));
    const Vec3d lin = world_lin_acc(t);
    const double temp = temperature(t);

    // Bias: base + temperature drift + Gauss-Markov instability (exact discretisation).
    if (dt != gm_dt_) {
        gm_dt_ = dt;
        gm_a_ = std::exp(-dt / cfg_.bias_corr_time_s);
        gm_sd_ = cfg_.bias_instability * std::sqrt(1 - gm_a_ * gm_a_);
    }
    const double a = gm_a_;
    const double gm_sd = gm_sd_;
    Vec3d bias{};
    for (int i = 0; i < 3; ++i) {
        gm_bias_[i] = a * gm_bias_[i] + gm_sd * normal_(noise_rng_);
        bias[i] = cfg_.bias_rad_s[i] +
                  cfg_.bias_temp_coeff_rad_s_per_c[i] * (temp - cfg_.temp_start_c) + gm_bias_[i];
    }

    const double gyr_sd = cfg_.gyro_noise_density * std::sqrt(cfg_.rate_hz);
    const double acc_sd = cfg_.accel_noise_density * std::sqrt(cfg_.rate_hz);
    for (int i = 0; i < 3; ++i) s.gyr[i] = w[i] + bias[i] + gyr_sd * normal_(noise_rng_);
    const Vec3d f = rotate_inv(q_, Vec3d{lin[0], lin[1], lin[2] + kStandardGravity});
    for (int i = 0; i < 3; ++i)
        s.acc[i] = cfg_.accel_scale[i] * f[i] + cross_axis(i, f) + cfg_.accel_bias_m_s2[i] +
                   acc_sd * normal_(noise_rng_);
    s.valid = kHasGyr | kHasAcc | kHasTemp;

    const Vec3d dist = disturbance(t);
    if (cfg_.has_mag) {
        // Magnetometer ticks on its own clock: sample k carries a reading when a tick fell in
        // (t_prev, t].
        const auto tick = mag_period_ns_ != 0
                              ? s.t_ns / mag_period_ns_
                              : static_cast<std::int64_t>(std::floor(
                                    static_cast<long double>(s.t_ns) *
                                        static_cast<long double>(cfg_.mag_rate_hz) / 1e9L +
                                    1e-9L));
        if (tick > last_mag_tick_) {
            last_mag_tick_ = tick;
            const double dip = cfg_.mag_dip_deg * kDegToRad;
            const Vec3d b_enu{dist[0], cfg_.mag_field_ut * std::cos(dip) + dist[1],
                              -cfg_.mag_field_ut * std::sin(dip) + dist[2]};
            const Vec3d m = rotate_inv(q_, b_enu);
            for (int i = 0; i < 3; ++i)
                s.mag[i] = cfg_.mag_scale[i] * m[i] + cfg_.mag_hard_iron_ut[i] +
                           cfg_.mag_noise_ut * normal_(noise_rng_);
            s.valid |= kHasMag;
        }
    }
    s.temp_c = temp + cfg_.temp_noise_c * normal_(noise_rng_);

    truth_.quat_wxyz = q_;
    truth_.bias_rad_s = bias;
    truth_.rate_rad_s = w;
    truth_.lin_acc_m_s2 = lin;
    truth_.temp_c = temp;
    truth_.at_rest = seg_ == Segment::rest;
    truth_.mag_disturbed = dist[0] != 0 || dist[1] != 0 || dist[2] != 0;
    truth_.mag_disturbance_ut = dist;
    return s;
}

void SimModel::set_rate(double rate_hz) {
    SimConfig c = cfg_;
    c.rate_hz = rate_hz;
    c.validate();
    if (count_ > 0) {
        // The next sample comes one new period after the last one.
        base_ns_ = prev_t_ns_;
        base_k_ = count_ - 1;
    }
    cfg_.rate_hz = rate_hz;
    update_periods();
}

void SimModel::set_profile(const std::string& profile) {
    SimConfig c = cfg_;
    c.profile = profile;
    c.validate();
    cfg_.profile = profile;
    next_is_rest_ = false;  // the user asked for this profile: show it now
    start_segment(prev_t_s_);
}

void SimModel::set_mag_disturbance(bool on) {
    if (on == cfg_.mag_disturbance) return;
    cfg_.mag_disturbance = on;
    if (on) {
        dist_len_s_ = 0;
        schedule_disturbance(prev_t_s_);
    }
}

}  // namespace imud
