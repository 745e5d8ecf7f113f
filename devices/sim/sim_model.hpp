// A deterministic IMU simulator: the physics and noise of the `sim:` backend, without threads
// or clocks, so tools and tests can generate exactly the stream the device would deliver.
//
// The sensor sits on a table, turns slowly about the vertical, and is sometimes picked up and
// moved, while its gyroscope bias drifts with a warming die. Noise levels are those of a
// consumer MEMS IMU (MPU-9250 / BMI160 datasheets).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "devices/sample.hpp"
#include "devices/units.hpp"

namespace imud {

struct DeviceUri;

/// Everything the simulation can vary. SI units (rad/s, m/s², µT, °C, s) unless the name says
/// otherwise; the URI takes degrees (see docs/devices.md) and from_uri() converts.
struct SimConfig {
    double rate_hz = 1000;  ///< output rate of gyro/acc [Hz], 1..8000
    /// Pacing only (SimDevice): due samples are emitted together every batch_ms [ms], 1..1000,
    /// as a driver reading a chip's FIFO at a watermark would. Timestamps stay per sample.
    double batch_ms = 10;
    std::uint64_t seed = 1;  ///< same seed (and config) → identical samples
    /// Gyroscope bias at temp_start_c [rad/s] (0.3, -0.2, 0.5) deg/s.
    Vec3d bias_rad_s{0.3 * kDegToRad, -0.2 * kDegToRad, 0.5 * kDegToRad};
    /// still | turns | mixed | motion | faces (each of six faces up in turn, held still
    /// face_time_s) | poses (the six faces, then six cube corners up) | tumble (turning
    /// through every direction, for the magnetometer)
    std::string profile = "mixed";
    double face_time_s = 5;  ///< profile faces: how long each face stays up [s]

    bool has_mag = true;
    double mag_rate_hz = 100;      ///< magnetometer output rate [Hz]; capped at rate_hz
    bool mag_disturbance = false;  ///< a magnet approaches now and then (20..60 s apart)
    double mag_field_ut = 48;      ///< Earth field magnitude [µT]
    double mag_dip_deg = 60;       ///< inclination, positive = field points down

    /// Die temperature: a warm-up T(t) = T0 + rise·(1 − exp(−t/τ)) with τ = rise / slope.
    double temp_start_c = 25;          ///< T0 [°C]
    double temp_rise_c = 8;            ///< total warm-up [°C]; 0 = constant temperature
    double temp_slope_c_per_s = 0.01;  ///< initial warm-up slope [°C/s]
    /// Gyro bias change per °C above temp_start_c [rad/s/°C] (0.02, -0.015, 0.01) deg/s/°C.
    Vec3d bias_temp_coeff_rad_s_per_c{0.02 * kDegToRad, -0.015 * kDegToRad, 0.01 * kDegToRad};

    /// White noise as rate noise density (angle random walk) [rad/s/√Hz]: the per-sample
    /// standard deviation is density·√rate_hz. 0.01 deg/s/√Hz (MPU-9250).
    double gyro_noise_density = 0.01 * kDegToRad;
    /// [m/s²/√Hz], 300 µg/√Hz (MPU-9250).
    double accel_noise_density = 300e-6 * kStandardGravity;
    double mag_noise_ut = 0.3;   ///< per magnetometer sample, rms [µT]
    double temp_noise_c = 0.01;  ///< reported temperature noise, rms [°C]
    /// Bias instability: a first-order Gauss-Markov process on each gyro axis with this
    /// stationary standard deviation [rad/s] (0.003 deg/s ≈ 11 deg/h) and correlation time.
    double bias_instability = 0.003 * kDegToRad;
    double bias_corr_time_s = 100;
    /// Constant accelerometer offset [m/s²].
    Vec3d accel_bias_m_s2{0.02, -0.03, 0.04};
    /// Accelerometer scale factor per axis: raw = scale·true + bias [1].
    Vec3d accel_scale{1, 1, 1};
    /// Cross-axis sensitivity, upper triangle (xy, xz, yz): raw_x += xy·true_y + xz·true_z,
    /// raw_y += yz·true_z [1].
    Vec3d accel_cross{0, 0, 0};
    /// Magnetometer hard iron [µT] and a diagonal soft iron: raw = scale·true + hard.
    Vec3d mag_hard_iron_ut{0, 0, 0};
    Vec3d mag_scale{1, 1, 1};

    /// Reads the `sim:` URI keys (documented in docs/devices.md). Throws UriError.
    static SimConfig from_uri(const DeviceUri& uri);
    /// Throws std::invalid_argument naming the first field out of range.
    void validate() const;
};

/// Ground truth of the last sample returned by SimModel::next().
struct SimTruth {
    std::array<double, 4> quat_wxyz{1, 0, 0, 0};  ///< orientation sensor → ENU, unit
    Vec3d bias_rad_s{};    ///< total gyro bias in the sample (base + temperature + instability)
    Vec3d rate_rad_s{};    ///< true angular rate, sensor frame, held over (t_prev, t]
    Vec3d lin_acc_m_s2{};  ///< true linear acceleration, ENU (excluding gravity)
    double temp_c = 0;     ///< true die temperature
    bool at_rest = true;   ///< no rotation and no linear acceleration
    bool mag_disturbed = false;  ///< a simulated magnet adds to the field
    Vec3d mag_disturbance_ut{};  ///< the extra field, ENU [µT]
};

/// Generates one sample per call, t_ns from 0 at the model's rate.
///
/// The orientation is integrated exactly: q_k = q_{k−1} ⊗ exp(½·ω_k·Δt), with ω_k the true
/// rate of sample k, so gyro truth and quaternion truth agree to rounding. The trajectory
/// (segments of rest, turns and motion) is drawn from its own random stream, so it does not
/// depend on the noise settings.
class SimModel {
public:
    /// Throws std::invalid_argument for an invalid config.
    explicit SimModel(const SimConfig& config);

    Sample next();
    /// Of the last sample returned by next() (the initial state before the first call).
    const SimTruth& truth() const { return truth_; }
    /// Time stamp the next call to next() will give [ns from the start].
    std::int64_t next_t_ns() const;
    /// Number of samples generated so far (= seq of the next sample).
    std::uint64_t count() const { return count_; }
    const SimConfig& config() const { return cfg_; }

    /// Live changes; time continues from the current sample. Throw std::invalid_argument.
    void set_rate(double rate_hz);
    void set_profile(const std::string& profile);  ///< starts a new segment now
    void set_mag_disturbance(bool on);

private:
    enum class Segment { rest, turn, motion, face_turn };
    struct Sine {
        double amp = 0, freq_hz = 0, phase = 0;
    };

    void start_segment(double t_s);
    void schedule_disturbance(double t_s);
    Vec3d body_rate(double t_s) const;      // sensor frame, before conversion of turns
    Vec3d world_lin_acc(double t_s) const;  // ENU
    double cross_axis(int axis, const Vec3d& f) const;
    double window(double t_s) const;  // 0 → 1 → 0 over the segment, smooth ends
    double temperature(double t_s) const;
    Vec3d disturbance(double t_s) const;  // ENU [µT]

    SimConfig cfg_;
    std::mt19937_64 path_rng_;   // trajectory: segments and their parameters
    std::mt19937_64 noise_rng_;  // sensor noise and bias instability
    std::mt19937_64 dist_rng_;   // magnetic disturbance events
    std::normal_distribution<double> normal_{0.0, 1.0};

    // Time base: t_ns(k) = base_ns_ + round((k − base_k_)·1e9 / rate) so rate changes keep time.
    std::int64_t base_ns_ = 0;
    std::uint64_t base_k_ = 0;
    std::uint64_t count_ = 0;
    double prev_t_s_ = 0;
    std::int64_t prev_t_ns_ = 0;
    std::int64_t last_mag_tick_ = -1;
    // Fast paths for the usual rates whose period is a whole number of ns (1000 Hz, 8 kHz...).
    std::int64_t period_ns_ = 0;                // 0 = not integral: use long double
    std::int64_t mag_period_ns_ = 0;            // same for the magnetometer
    double gm_dt_ = -1, gm_a_ = 1, gm_sd_ = 0;  // Gauss-Markov coefficients cached for this dt
    void update_periods();

    std::array<double, 4> q_{1, 0, 0, 0};
    Vec3d gm_bias_{};  // Gauss-Markov part of the bias

    Segment seg_ = Segment::rest;
    double seg_start_s_ = 0, seg_len_s_ = 0, seg_ramp_s_ = 0;
    double turn_rate_ = 0;                             // about the vertical [rad/s]
    std::array<std::array<Sine, 2>, 3> rate_sines_{};  // per sensor axis
    std::array<Sine, 3> acc_sines_{};                  // per ENU axis
    bool next_is_rest_ = false;
    int face_ = 0;       // profile faces: index of the face up (or turned to)
    Vec3d face_rate_{};  // the constant body rate of a face_turn [rad/s]
    void start_face_turn();

    double dist_start_s_ = 0, dist_len_s_ = 0;
    Vec3d dist_vec_ut_{};  // peak extra field, ENU

    SimTruth truth_;
};

}  // namespace imud
