#include "estimator/allan.hpp"

#include <algorithm>
#include <numbers>
#include <numeric>

namespace imud::est {

namespace {

// Distinct cluster sizes m ≈ 10^(k/per_decade) from 1 to m_max.
std::vector<std::size_t> allan_cluster_sizes(std::size_t m_max, int per_decade) {
    std::vector<std::size_t> ms;
    for (int k = 0;; ++k) {
        const auto m = static_cast<std::size_t>(
            std::llround(std::pow(10.0, static_cast<double>(k) / per_decade)));
        if (m > m_max) break;
        if (ms.empty() || m != ms.back()) ms.push_back(m);
    }
    return ms;
}

// Central log-log slope over ±2 points (one-sided at the ends): one-step slopes of the
// low-τ integer cluster sizes and of noisy long-τ points are too rough to select lines.
void allan_local_slopes(std::vector<AllanPoint>& c) {
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(c.size());
    for (std::ptrdiff_t i = 0; i < n; ++i) {
        const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i - 2);
        const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(n - 1, i + 2);
        if (hi == lo) continue;
        c[i].slope = std::log(c[hi].adev / c[lo].adev) / std::log(c[hi].tau_s / c[lo].tau_s);
    }
}

struct LineFit {
    double log_intercept = NAN;  // ln σ at τ = 1 s of the fixed-slope line
    std::size_t points = 0;
};

// Longest run of reliable points with |slope - s| <= tol, and the line of slope s through it
// (the least-squares intercept of a fixed slope is the mean of ln σ - s ln τ).
LineFit allan_fit_line(const std::vector<AllanPoint>& c, double s, const AllanParams& p) {
    std::size_t best_begin = 0, best_len = 0, begin = 0, len = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const bool ok = c[i].clusters >= p.min_fit_clusters && std::isfinite(c[i].slope) &&
                        std::abs(c[i].slope - s) <= p.slope_tolerance && c[i].adev > 0;
        if (!ok) {
            len = 0;
            continue;
        }
        if (len == 0) begin = i;
        if (++len > best_len) {
            best_len = len;
            best_begin = begin;
        }
    }
    LineFit f;
    if (best_len < 3) return f;
    double sum = 0;
    for (std::size_t i = best_begin; i < best_begin + best_len; ++i)
        sum += std::log(c[i].adev) - s * std::log(c[i].tau_s);
    f.log_intercept = sum / static_cast<double>(best_len);
    f.points = best_len;
    return f;
}

}  // namespace

std::vector<AllanPoint> allan_deviation(std::span<const double> rate, double dt_s,
                                        const AllanParams& params) {
    const std::size_t n = rate.size();
    if (n < params.min_samples || n < 2 || !(dt_s > 0)) return {};
    // The angle θ_k = dt·Σ_{i<k} (ω_i - mean); the mean does not change σ (second differences
    // cancel a constant rate) but keeps θ small, so its differences lose no precision.
    const double mean = std::accumulate(rate.begin(), rate.end(), 0.0) / static_cast<double>(n);
    std::vector<double> theta(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + (rate[i] - mean) * dt_s;

    const auto m_max = static_cast<std::size_t>(static_cast<double>(n) * params.max_tau_fraction);
    std::vector<AllanPoint> curve;
    for (const std::size_t m :
         allan_cluster_sizes(std::max<std::size_t>(m_max, 1), std::max(params.per_decade, 1))) {
        // σ²(τ) = Σ_k (θ_{k+2m} - 2θ_{k+m} + θ_k)² / (2 τ² (N - 2m + 1)), k = 0 .. N-2m.
        const std::size_t terms = n + 1 - 2 * m;
        double sum = 0;
        for (std::size_t k = 0; k < terms; ++k) {
            const double d = theta[k + 2 * m] - 2 * theta[k + m] + theta[k];
            sum += d * d;
        }
        AllanPoint p;
        p.m = m;
        p.tau_s = static_cast<double>(m) * dt_s;
        p.adev = std::sqrt(sum / (2 * p.tau_s * p.tau_s * static_cast<double>(terms)));
        p.clusters = static_cast<double>(n) / static_cast<double>(m);
        curve.push_back(p);
    }
    allan_local_slopes(curve);
    return curve;
}

AllanNoise allan_noise_terms(const std::vector<AllanPoint>& curve, const AllanParams& params) {
    AllanNoise r;
    if (curve.empty()) return r;
    // N: σ = N/√τ, read at τ = 1 s. K: σ = K·√(τ/3), read at τ = 3 s.
    if (const LineFit f = allan_fit_line(curve, -0.5, params); f.points > 0) {
        r.arw = std::exp(f.log_intercept);
        r.arw_points = f.points;
    }
    if (const LineFit f = allan_fit_line(curve, 0.5, params); f.points > 0) {
        r.rrw = std::exp(f.log_intercept + 0.5 * std::log(3.0));
        r.rrw_points = f.points;
    }
    const auto min =
        std::min_element(curve.begin(), curve.end(),
                         [](const AllanPoint& a, const AllanPoint& b) { return a.adev < b.adev; });
    // 0.664 = √(2 ln 2 / π): the flat floor of flicker (bias instability) noise is 0.664·B.
    r.bias_instability = min->adev / std::sqrt(2 * std::log(2.0) / std::numbers::pi);
    r.bias_tau_s = min->tau_s;
    r.bias_is_upper_bound = (min + 1 == curve.end());
    return r;
}

SampleInterval fixed_sample_interval(std::span<const std::int64_t> t_ns,
                                     const AllanParams& params) {
    SampleInterval r;
    if (t_ns.size() < params.min_samples) {
        r.error = "too short: " + std::to_string(t_ns.size()) +
                  " samples; the Allan deviation needs at least " +
                  std::to_string(params.min_samples) +
                  " (seconds of still data for the random walk, hours for bias instability)";
        return r;
    }
    std::vector<std::int64_t> dt(t_ns.size() - 1);
    for (std::size_t i = 1; i < t_ns.size(); ++i) {
        dt[i - 1] = t_ns[i] - t_ns[i - 1];
        if (dt[i - 1] <= 0) {
            r.error = "time stamps do not increase at sample " + std::to_string(i);
            return r;
        }
    }
    std::vector<std::int64_t> sorted = dt;
    const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
    std::nth_element(sorted.begin(), mid, sorted.end());
    const double med = static_cast<double>(*mid);
    std::size_t off = 0;
    for (std::size_t i = 0; i < dt.size(); ++i) {
        const double d = static_cast<double>(dt[i]);
        if (d > 5 * med) {
            r.error = "a gap of " + std::to_string(d * 1e-9) + " s (" + std::to_string(d / med) +
                      " sample intervals) after sample " + std::to_string(i) +
                      "; the Allan deviation needs a fixed sample interval";
            return r;
        }
        if (std::abs(d - med) > 0.25 * med) ++off;
    }
    if (static_cast<double>(off) > 0.05 * static_cast<double>(dt.size())) {
        r.error = "the sample spacing is too irregular: " + std::to_string(off) + " of " +
                  std::to_string(dt.size()) + " intervals differ from the median " +
                  std::to_string(med * 1e-6) +
                  " ms by more than 25 %; the Allan deviation needs a fixed sample interval";
        return r;
    }
    r.dt_s = med * 1e-9;
    return r;
}

}  // namespace imud::est
