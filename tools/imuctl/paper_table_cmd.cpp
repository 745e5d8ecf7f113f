// imuctl paper-table: the paper's Table I (mean gyro-z bias left after compensation, per sample
// interval) for none / static / paper / hybrid, on a BROAD trial and on a simulated long run
// whose bias drifts with temperature, plus the series behind Figs. 4-6 (--plots DIR).
//
// Residual bias of a method at sample k: r_k = b_true,z(k) - b̂_z(k) [deg/s], the bias left in
// the corrected rate (corrected = raw - b̂ = ω + r). Same sign as the paper's Table I, whose
// "without compensation" column is the raw bias. Table entries: mean of r_k over the interval.
//   sim:   b_true from the simulator (base + temperature + instability), exact per sample.
//          Intervals: the paper's four sample ranges (scaled if --sim-seconds is not 18000).
//          static: mean raw gyro over the paper's calibration range (samples 9e4..2.4e5),
//          applied to the whole run with hindsight, as the paper's table does.
//   trial: b_true interpolated linearly in time between the mean raw gyro of the first and of
//          the last rest (BROAD DATA_NOTES: the bias is stable to ~0.01-0.03 deg/s).
//          Intervals: the motion phases (movement == 1), where compensation matters.
//          static: mean raw gyro over the first rest (a calibration at power-on).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "devices/sim/sim_model.hpp"
#include "estimator/estimator.hpp"
#include "estimator/params.hpp"
#include "tools/imuctl/commands.hpp"
#include "tools/imuctl/offline_io.hpp"
#include "tools/imuctl/offline_run.hpp"
#include "tools/imuctl/plot_script.hpp"

namespace imuctl {

namespace est = imud::est;
namespace fs = std::filesystem;

namespace {

using imud::est::kRadToDeg;
constexpr std::size_t kPlotPoints = 3000;  // per series: PNGs stay ~100 KB, shapes stay visible

struct Interval {
    std::size_t begin = 0, end = 0;  ///< sample indices [begin, end)
    std::string label;
};

/// One data set with everything needed to score the four methods on it.
struct Run {
    std::string key;  ///< "sim" or "trial": file names, JSON keys
    std::string title;
    std::vector<imud::Sample> samples;
    std::vector<double> true_bias_z;  ///< [rad/s] per sample
    std::vector<Interval> intervals;
    est::Params base;
    bool static_hindsight = false;
};

struct MethodResult {
    est::Method method;
    std::vector<double> bias_z;       ///< b̂_z per sample [rad/s]
    std::vector<double> corrected_z;  ///< raw − b̂ [rad/s]
    std::vector<bool> stationary;
    std::vector<double> acc_dev;        ///< A = | |a| − g0 | [m/s²]
    std::vector<double> mean_residual;  ///< per interval [deg/s]
};

MethodResult run_method(const Run& run, est::Method m) {
    est::Params p = run.base;
    p.method = m;
    est::Estimator e(p);
    MethodResult r{m, {}, {}, {}, {}, {}};
    const std::size_t n = run.samples.size();
    r.bias_z.resize(n);
    r.corrected_z.resize(n);
    r.stationary.resize(n);
    r.acc_dev.resize(n);
    std::int64_t prev = -1;
    for (std::size_t k = 0; k < n; ++k) {
        const auto& s = run.samples[k];
        const est::Output o = e.update(to_input(s, prev));
        prev = s.t_ns;
        r.bias_z[k] = o.bias[2];
        r.corrected_z[k] = o.gyr_corrected[2];
        r.stationary[k] = o.stationary;
        r.acc_dev[k] = o.acc_deviation;
    }
    if (m == est::Method::fixed && run.static_hindsight && n > 0) {
        const double b = r.bias_z.back();  // the interval's mean, known once it has ended
        for (std::size_t k = 0; k < n; ++k) {
            r.bias_z[k] = b;
            r.corrected_z[k] = run.samples[k].gyr[2] - b;
        }
    }
    for (const auto& iv : run.intervals) {
        double sum = 0;
        std::size_t cnt = 0;
        for (std::size_t k = iv.begin; k < iv.end; ++k) {
            const double res = run.true_bias_z[k] - r.bias_z[k];
            if (std::isnan(res)) continue;
            sum += res;
            ++cnt;
        }
        r.mean_residual.push_back(cnt > 0 ? sum / static_cast<double>(cnt) * kRadToDeg
                                          : std::nan(""));
    }
    return r;
}

// ---- the two data sets ------------------------------------------------------------------

std::string sample_label(std::size_t first, std::size_t last) {
    // Paper style: 1-based sample numbers.
    return std::to_string(first + 1) + " ... " + std::to_string(last);
}

Run make_sim_run(double seconds, std::uint64_t seed, const std::string& profile) {
    imud::SimConfig c;
    c.rate_hz = 20;  // the paper's sampling frequency
    c.seed = seed;
    c.profile = profile;
    c.mag_rate_hz = 20;
    // A slow warm-up that lasts the whole run (τ = 5000 s), with a strong z temperature
    // coefficient: the bias keeps moving, which is what defeats a one-off static calibration.
    c.temp_rise_c = 20;
    c.temp_slope_c_per_s = 20.0 / 5000.0;
    c.bias_temp_coeff_rad_s_per_c[2] = 0.04 * imud::kDegToRad;
    try {
        c.validate();
    } catch (const std::invalid_argument& e) {
        throw Failure(kUsage, std::string("simulation: ") + e.what());
    }
    imud::SimModel model(c);
    Run run;
    run.key = "sim";
    const auto n = static_cast<std::size_t>(std::llround(seconds * c.rate_hz));
    {
        std::ostringstream t;
        t << "simulated run, 20 Hz, " << seconds << " s (" << n << " samples), profile " << profile
          << ", gyro-z bias drifting with temperature";
        run.title = t.str();
    }
    run.samples.reserve(n);
    run.true_bias_z.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        run.samples.push_back(model.next());
        run.true_bias_z.push_back(model.truth().bias_rad_s[2]);
    }
    // The paper's intervals in samples of 360000, scaled to this run's length.
    const double scale = static_cast<double>(n) / 360000.0;
    auto at = [&](double paper_sample) {
        return std::min(n, static_cast<std::size_t>(std::llround(paper_sample * scale)));
    };
    for (auto [a, b] : std::array<std::pair<double, double>, 4>{
             {{0, 6e3}, {2e4, 6e4}, {9e4, 2.4e5}, {3e5, 3.5e5}}}) {
        Interval iv{at(a), at(b), ""};
        iv.label = sample_label(iv.begin, iv.end);
        run.intervals.push_back(iv);
    }
    run.base.rate_hz = c.rate_hz;
    run.base.static_start = static_cast<double>(at(9e4)) / c.rate_hz;
    run.base.static_end = static_cast<double>(at(2.4e5)) / c.rate_hz;
    run.static_hindsight = true;
    return run;
}

Run make_trial_run(const std::string& path) {
    Run run;
    run.key = "trial";
    ImuLog log = read_imu_log(path);
    const CsvTable table = read_csv_table(path, {"t_s", "movement"}, false);
    if (table.rows() != log.samples.size())
        throw Failure(kInputError, path + ": rows differ between the two reads");
    const auto& mv = table.col("movement");
    std::vector<int> movement(mv.size());
    for (std::size_t k = 0; k < mv.size(); ++k) {
        if (mv[k] != 0.0 && mv[k] != 1.0) throw table.error_at(k, "movement", "must be 0 or 1");
        movement[k] = mv[k] == 1.0 ? 1 : 0;
    }
    // Segments: runs of equal movement flags.
    std::vector<std::pair<std::size_t, std::size_t>> rests, moves;
    for (std::size_t k = 0; k < movement.size();) {
        std::size_t e = k;
        while (e < movement.size() && movement[e] == movement[k]) ++e;
        (movement[k] == 0 ? rests : moves).emplace_back(k, e);
        k = e;
    }
    if (rests.size() < 2 || moves.empty())
        throw Failure(kInputError, path +
                                       ": needs a first rest, motion and a final rest "
                                       "(movement column)");
    auto mean_gz = [&](std::pair<std::size_t, std::size_t> seg, double& t_mid) {
        double sum = 0;
        for (std::size_t k = seg.first; k < seg.second; ++k) sum += log.samples[k].gyr[2];
        t_mid = 0.5e-9 *
                static_cast<double>(log.samples[seg.first].t_ns + log.samples[seg.second - 1].t_ns);
        return sum / static_cast<double>(seg.second - seg.first);
    };
    double t0 = 0, t1 = 0;
    const double b0 = mean_gz(rests.front(), t0);
    const double b1 = mean_gz(rests.back(), t1);
    run.true_bias_z.resize(log.samples.size());
    for (std::size_t k = 0; k < log.samples.size(); ++k) {
        const double t = static_cast<double>(log.samples[k].t_ns) * 1e-9;
        const double f = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
        run.true_bias_z[k] = b0 + f * (b1 - b0);
    }
    for (const auto& m : moves) {
        Interval iv{m.first, m.second, ""};
        char buf[64];
        std::snprintf(buf, sizeof buf, "motion %.1f-%.1f s",
                      static_cast<double>(log.samples[m.first].t_ns) * 1e-9,
                      static_cast<double>(log.samples[m.second - 1].t_ns) * 1e-9);
        iv.label = buf;
        run.intervals.push_back(iv);
    }
    const double dt = median_dt_s(log.samples);
    if (dt > 0) run.base.rate_hz = 1.0 / dt;
    const double t_first = static_cast<double>(log.samples.front().t_ns) * 1e-9;
    run.base.static_start = 0;
    run.base.static_end =
        static_cast<double>(log.samples[rests.front().second - 1].t_ns) * 1e-9 - t_first;
    // The paper's n_lim (60 s) and τ_u (10 s) are longer than BROAD's 10-18 s breaks; scaled
    // down so the paper method gets to train at all (overridable with --param).
    run.base.switch_time = 3;
    run.base.paper_window = 5;
    std::ostringstream t;
    t << "BROAD trial " << fs::path(path).filename().string() << ", " << log.samples.size()
      << " samples, " << moves.size() << " motion phases";
    run.title = t.str();
    run.samples = std::move(log.samples);
    return run;
}

// ---- output -----------------------------------------------------------------------------

std::string sci(double v) {
    if (std::isnan(v)) return "nan";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

void print_table(const Run& run, const std::vector<MethodResult>& res) {
    std::cout << run.title << "\nmean residual gyro-z bias b_true - b_est per interval [deg/s]\n";
    std::vector<std::string> head{run.key == "sim" ? "samples" : "interval"};
    for (const auto& r : res) head.emplace_back(est::method_name(r.method));
    std::vector<std::vector<std::string>> rows{head};
    for (std::size_t i = 0; i < run.intervals.size(); ++i) {
        std::vector<std::string> row{run.intervals[i].label};
        for (const auto& r : res) row.push_back(sci(r.mean_residual[i]));
        rows.push_back(row);
    }
    std::vector<std::size_t> w(head.size(), 0);
    for (const auto& r : rows)
        for (std::size_t c = 0; c < r.size(); ++c) w[c] = std::max(w[c], r[c].size());
    for (const auto& r : rows) {
        std::string line;
        for (std::size_t c = 0; c < r.size(); ++c) {
            const std::string pad(w[c] - r[c].size(), ' ');
            line += c == 0 ? r[c] + pad : "  " + pad + r[c];  // numbers right-aligned
        }
        std::cout << line << "\n";
    }
    std::cout << "\n";
}

nlohmann::json table_json(const Run& run, const std::vector<MethodResult>& res) {
    nlohmann::json j;
    j["title"] = run.title;
    j["definition"] = "mean over the interval of b_true_z - b_est_z [deg/s]";
    j["intervals"] = nlohmann::json::array();
    for (std::size_t i = 0; i < run.intervals.size(); ++i) {
        nlohmann::json iv{{"label", run.intervals[i].label},
                          {"begin", run.intervals[i].begin},
                          {"end", run.intervals[i].end}};
        for (const auto& r : res) iv[est::method_name(r.method)] = r.mean_residual[i];
        j["intervals"].push_back(iv);
    }
    return j;
}

// Block-aggregated series so a 360000-sample run becomes ~3000 plot points: rates are block
// means (the bias offset is what the figures show), A the block maximum (spikes open the
// switch), the switch closed only if closed for the whole block.
void write_series(const Run& run, const std::vector<MethodResult>& res, const fs::path& file) {
    OutputFile out(file.string());
    std::string buf = "t_s,acc_dev_max_m_s2,switch_closed_paper,raw_z_deg_s,true_bias_z_deg_s";
    for (const auto& r : res) {
        const std::string m = est::method_name(r.method);
        buf += ",corrected_z_" + m + "_deg_s,bias_z_" + m + "_deg_s";
    }
    buf += '\n';
    const MethodResult* paper = nullptr;
    for (const auto& r : res)
        if (r.method == est::Method::paper) paper = &r;
    const std::size_t n = run.samples.size();
    const std::size_t block = std::max<std::size_t>(1, (n + kPlotPoints - 1) / kPlotPoints);
    for (std::size_t b = 0; b < n; b += block) {
        const std::size_t e = std::min(n, b + block);
        const double cnt = static_cast<double>(e - b);
        double a_max = 0, raw = 0, truth = 0;
        bool closed = true;
        for (std::size_t k = b; k < e; ++k) {
            raw += run.samples[k].gyr[2];
            truth += run.true_bias_z[k];
            if (paper != nullptr) {
                a_max = std::max(a_max, paper->acc_dev[k]);
                closed = closed && paper->stationary[k];
            }
        }
        append_seconds(buf, run.samples[b].t_ns);
        for (double v :
             {a_max, closed ? 1.0 : 0.0, raw / cnt * kRadToDeg, truth / cnt * kRadToDeg}) {
            buf += ',';
            append_number(buf, v);
        }
        for (const auto& r : res) {
            double c = 0, bz = 0;
            for (std::size_t k = b; k < e; ++k) {
                c += r.corrected_z[k];
                bz += r.bias_z[k];
            }
            buf += ',';
            append_number(buf, c / cnt * kRadToDeg);
            buf += ',';
            append_number(buf, bz / cnt * kRadToDeg);
        }
        buf += '\n';
    }
    out.stream() << buf;
    out.finish();
}

struct PaperOptions {
    std::string trial, plots, plot_script;
    bool sim = false;
    double sim_seconds = 18000;
    std::uint64_t seed = 1;
    std::string sim_profile = "mixed";
    EstimatorArgs est;
};

void run_paper_table(const PaperOptions& o, const GlobalOptions& g) {
    if (o.trial.empty() && !o.sim)
        throw Failure(kUsage, "paper-table needs --trial FILE and/or --sim");
    if (!o.est.method.empty())
        throw Failure(kUsage, "paper-table runs every method; --method is not used");
    if (!(o.sim_seconds >= 60 && o.sim_seconds <= 1e6))
        throw Failure(kUsage, "--sim-seconds must be within [60, 1e6]");
    std::vector<Run> runs;
    if (!o.trial.empty()) runs.push_back(make_trial_run(o.trial));
    if (o.sim) runs.push_back(make_sim_run(o.sim_seconds, o.seed, o.sim_profile));

    nlohmann::json j = nlohmann::json::object();
    std::vector<std::string> keys;
    for (Run& run : runs) {
        // --param overrides apply on top of the run's own settings, to every method.
        std::vector<std::string> set;
        const est::Params user = params_from_args(o.est, &set);
        for (const auto& name : set)
            est::set_param(run.base, name, est::get_param(user, name).value_or(""));
        std::vector<MethodResult> res;
        for (est::Method m :
             {est::Method::none, est::Method::fixed, est::Method::paper, est::Method::hybrid})
            res.push_back(run_method(run, m));
        if (g.json) {
            j[run.key] = table_json(run, res);
        } else {
            print_table(run, res);
        }
        if (!o.plots.empty()) {
            std::error_code ec;
            fs::create_directories(o.plots, ec);
            if (ec) throw Failure(kInputError, "cannot create " + o.plots + ": " + ec.message());
            write_series(run, res, fs::path(o.plots) / ("paper_series_" + run.key + ".csv"));
            keys.push_back(run.key);
        }
    }
    if (g.json) std::cout << j.dump(2) << "\n";
    if (!o.plots.empty()) {
        std::vector<std::string> args{o.plots};
        args.insert(args.end(), keys.begin(), keys.end());
        run_plot_script(find_plot_script(o.plot_script, "IMUD_PAPER_PLOTS", "paper_plots.py"),
                        args);
    }
}

}  // namespace

void register_paper_table(CLI::App& app, GlobalOptions& g) {
    auto o = std::make_shared<PaperOptions>();
    auto* cmd = app.add_subcommand(
        "paper-table",
        "reproduce the paper's Table I (mean residual gyro-z bias per interval for none, static, "
        "paper, hybrid) on a BROAD trial and/or a simulated 18000 s run; --plots writes Figs. 4-6");
    cmd->add_option("--trial", o->trial, "BROAD trial CSV (needs the movement column)");
    cmd->add_flag("--sim", o->sim, "simulated 20 Hz run with a temperature-driven bias drift");
    cmd->add_option("--sim-seconds", o->sim_seconds,
                    "length of the simulated run [s] (default 18000)");
    cmd->add_option("--seed", o->seed, "simulation seed (default 1)");
    cmd->add_option("--sim-profile", o->sim_profile,
                    "simulated motion: mixed (default; rests, turns, pick-ups that tilt the "
                    "sensor) or turns (level, rests and turns about the vertical only)")
        ->check(CLI::IsMember({"mixed", "turns", "still", "motion"}));
    cmd->add_option("--plots", o->plots, "write series CSVs and PNGs (Figs. 4-6) into DIR");
    cmd->add_option("--plot-script", o->plot_script, "path of tools/paper_plots.py");
    add_estimator_options(*cmd, o->est);
    cmd->callback([o, &g] { run_paper_table(*o, g); });
}

}  // namespace imuctl
