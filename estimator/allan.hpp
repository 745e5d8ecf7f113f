// Overlapping Allan deviation of a rate signal sampled at a fixed interval (IEEE Std 952-1997
// Annex C, IEEE Std 1554-2005), and the standard noise terms read off its log-log curve:
// angle random walk N (slope -1/2), bias instability B (the flat minimum) and rate random walk
// K (slope +1/2). Pure: no I/O, clocks or globals. Units follow the input: for a gyro in rad/s,
// N is in rad/s/√Hz (= rad/√s), B in rad/s, K in rad/s/√s; for an accelerometer in m/s²,
// N is the velocity random walk in m/s/√s.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imud::est {

struct AllanParams {
    int per_decade = 10;               ///< cluster sizes per decade of τ (log spaced, distinct)
    double max_tau_fraction = 1 / 9.;  ///< longest τ as a fraction of the log's length
    std::size_t min_samples = 256;     ///< shorter inputs are refused
    /// Points used to fit the -1/2 and +1/2 lines need at least this many τ-long clusters
    /// (N·dt/τ); the estimate's relative error is roughly 1/√(2·clusters), ~13 % at 30.
    double min_fit_clusters = 30;
    double slope_tolerance = 0.1;  ///< |local slope - expected| for a point to join a line fit
};

struct AllanPoint {
    double tau_s = 0;     ///< cluster time τ = m·dt [s]
    double adev = 0;      ///< Allan deviation σ(τ), in the input's unit
    std::size_t m = 0;    ///< samples per cluster
    double clusters = 0;  ///< N/m: independent clusters in the log (estimate quality)
    double slope = NAN;   ///< local log-log slope d ln σ / d ln τ (central, over ±2 points)
};

/// The curve at log-spaced τ from dt to max_tau_fraction·N·dt, computed through the angle
/// (cumulative sum) in O(N) per τ. Empty if rate has fewer than params.min_samples values.
std::vector<AllanPoint> allan_deviation(std::span<const double> rate, double dt_s,
                                        const AllanParams& params = {});

struct AllanNoise {
    /// Angle (velocity) random walk: the -1/2 line at τ = 1 s [unit·√s]; NaN if no point
    /// of the curve has that slope.
    double arw = NAN;
    std::size_t arw_points = 0;  ///< curve points the -1/2 line was fitted through
    /// Bias instability: min σ / 0.664 (√(2 ln 2 / π), the flicker-noise floor's factor) [unit].
    double bias_instability = NAN;
    double bias_tau_s = NAN;  ///< τ of the minimum
    /// True if the minimum is the last point (the curve still falls): B is then an upper bound.
    bool bias_is_upper_bound = false;
    /// Rate random walk: the +1/2 line at τ = 3 s [unit/√s]; NaN unless the curve rises with
    /// slope +1/2 over at least three reliable points.
    double rrw = NAN;
    std::size_t rrw_points = 0;
};

/// Reads N, B and K off a curve from allan_deviation (IEEE 952 Annex C; El-Sheimy et al. 2008):
/// each line is fitted (fixed slope, least squares in log-log) through the longest run of
/// consecutive points whose local slope is within slope_tolerance of its own.
AllanNoise allan_noise_terms(const std::vector<AllanPoint>& curve, const AllanParams& params = {});

struct SampleInterval {
    double dt_s = 0;    ///< median interval [s]; 0 if refused
    std::string error;  ///< why the time stamps cannot be used; empty if usable
};

/// The fixed sample interval of time stamps t_ns (CLOCK_MONOTONIC or log time, ns). Refuses
/// (error set) fewer than min_samples stamps, non-increasing stamps, any gap longer than 5
/// median intervals, and spacing where more than 5 % of the intervals are off the median by
/// more than 25 %.
SampleInterval fixed_sample_interval(std::span<const std::int64_t> t_ns,
                                     const AllanParams& params = {});

}  // namespace imud::est
