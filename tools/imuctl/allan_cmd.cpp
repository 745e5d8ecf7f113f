// imuctl allan LOG.csv: the overlapping Allan deviation of a still log (est::allan_deviation),
// per axis of the gyro or accelerometer, with the noise terms read off it (N, B, K) in SI and
// in datasheet units; --csv writes the curve, --plot a log-log PNG (tools/allan_plot.py).

#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "estimator/allan.hpp"
#include "tools/imuctl/commands.hpp"
#include "tools/imuctl/offline_io.hpp"
#include "tools/imuctl/plot_script.hpp"

namespace imuctl {

namespace {

namespace fs = std::filesystem;

struct AllanOptions {
    std::string in, axis = "all", sensor = "gyro", csv, plot, plot_script;
    double from_s = NAN, to_s = NAN;
    bool json = false;
};

// Datasheet units: a factor from SI and a label, per noise term.
struct AllanUnits {
    const char* si_curve;  // curve column suffix and SI labels
    double curve_factor;
    const char* curve_label;
    const char *n_si, *b_si, *k_si;
    double n_factor, b_factor, k_factor;
    const char *n_label, *b_label, *k_label;
};

constexpr double kR2D = 180.0 / std::numbers::pi;
constexpr double kG0 = 9.80665;
const AllanUnits kGyroUnits{
    "deg_s",   kR2D,        "deg/s",          "rad/s/sqrt(Hz)", "rad/s", "rad/s/sqrt(s)",
    kR2D * 60, kR2D * 3600, kR2D * 3600 * 60, "deg/sqrt(h)",    "deg/h", "deg/h/sqrt(h)"};
const AllanUnits kAccUnits{"m_s2", 1.0,       "m/s^2",     "m/s/sqrt(s)", "m/s^2", "m/s^2/sqrt(s)",
                           60,     1e6 / kG0, 3600.0 * 60, "m/s/sqrt(h)", "ug",    "m/s/h/sqrt(h)"};

struct AxisResult {
    char name;
    std::vector<imud::est::AllanPoint> curve;
    imud::est::AllanNoise noise;
};

std::string allan_num(double v, int digits = 4) {
    if (std::isnan(v)) return "-";
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

// The samples inside [from, to] of the log's own t_s; all must carry the chosen sensor.
std::vector<imud::Sample> allan_window(const ImuLog& log, const AllanOptions& o,
                                       imud::SampleField field) {
    std::vector<imud::Sample> v;
    for (const auto& s : log.samples) {
        const double t = static_cast<double>(s.t_ns) * 1e-9;
        if ((!std::isnan(o.from_s) && t < o.from_s) || (!std::isnan(o.to_s) && t > o.to_s))
            continue;
        if (!s.has(field))
            throw Failure(kInputError, log.name + ": data row " + std::to_string(s.seq + 1) +
                                           " has no " + o.sensor +
                                           " reading; the Allan deviation needs every sample");
        v.push_back(s);
    }
    return v;
}

std::vector<int> allan_axes(const std::string& axis) {
    if (axis == "all") return {0, 1, 2};
    return {axis[0] - 'x'};
}

void write_allan_csv(const std::string& path, const std::vector<AxisResult>& axes,
                     const AllanUnits& u) {
    OutputFile out(path);
    std::string buf = "tau_s";
    for (const auto& a : axes) buf += std::string(",adev_") + a.name + "_" + u.si_curve;
    buf += '\n';
    for (std::size_t i = 0; i < axes.front().curve.size(); ++i) {
        append_number(buf, axes.front().curve[i].tau_s);
        for (const auto& a : axes) {
            buf += ',';
            append_number(buf, a.curve[i].adev * u.curve_factor);
        }
        buf += '\n';
    }
    out.stream() << buf;
    out.finish();
}

void print_allan_text(const ImuLog& log, const std::vector<AxisResult>& axes, std::size_t n,
                      double dt, const AllanOptions& o, const AllanUnits& u) {
    const auto& c = axes.front().curve;
    std::cout << log.name << ": " << o.sensor << ", " << n << " samples at " << allan_num(1 / dt, 6)
              << " Hz (" << allan_num(static_cast<double>(n) * dt, 6) << " s), tau "
              << allan_num(c.front().tau_s) << " .. " << allan_num(c.back().tau_s) << " s\n"
              << "axis  N [" << u.n_label << "]  B [" << u.b_label << "] at tau [s]  K ["
              << u.k_label << "]   |  N [" << u.n_si << "]  B [" << u.b_si << "]  K [" << u.k_si
              << "]\n";
    for (const auto& a : axes) {
        const auto& t = a.noise;
        const std::string bound = t.bias_is_upper_bound ? "<" : "";
        std::cout << a.name << "     " << allan_num(t.arw * u.n_factor) << "  " << bound
                  << allan_num(t.bias_instability * u.b_factor) << " at " << allan_num(t.bias_tau_s)
                  << "  " << allan_num(t.rrw * u.k_factor) << "   |  " << allan_num(t.arw) << "  "
                  << bound << allan_num(t.bias_instability) << "  " << allan_num(t.rrw) << "\n";
    }
    std::cout << "(N: -1/2 line at tau = 1 s; B: minimum / 0.664, '<' = the curve still falls "
                 "at the longest tau; K: +1/2 line at tau = 3 s, '-' = no such slope)\n";
}

nlohmann::json allan_json(const ImuLog& log, const std::vector<AxisResult>& axes, std::size_t n,
                          double dt, const AllanOptions& o, const AllanUnits& u) {
    nlohmann::json j;
    j["log"] = log.name;
    j["sensor"] = o.sensor;
    j["samples"] = n;
    j["dt_s"] = dt;
    auto val = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
    for (const auto& a : axes) {
        const auto& t = a.noise;
        auto& x = j["axes"][std::string(1, a.name)];
        x["n_si"] = val(t.arw);
        x["n"] = val(t.arw * u.n_factor);
        x["n_points"] = t.arw_points;
        x["b_si"] = val(t.bias_instability);
        x["b"] = val(t.bias_instability * u.b_factor);
        x["b_tau_s"] = val(t.bias_tau_s);
        x["b_upper_bound"] = t.bias_is_upper_bound;
        x["k_si"] = val(t.rrw);
        x["k"] = val(t.rrw * u.k_factor);
        x["k_points"] = t.rrw_points;
    }
    j["units"] = {{"n_si", u.n_si}, {"n", u.n_label}, {"b_si", u.b_si},
                  {"b", u.b_label}, {"k_si", u.k_si}, {"k", u.k_label}};
    return j;
}

void run_allan(const AllanOptions& o, const GlobalOptions& g) {
    const bool gyro = o.sensor == "gyro";
    const AllanUnits& u = gyro ? kGyroUnits : kAccUnits;
    const ImuLog log = read_imu_log(o.in);
    const auto samples = allan_window(log, o, gyro ? imud::kHasGyr : imud::kHasAcc);
    std::vector<std::int64_t> t(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) t[i] = samples[i].t_ns;
    const auto interval = imud::est::fixed_sample_interval(t);
    if (!interval.error.empty()) throw Failure(kInputError, log.name + ": " + interval.error);

    std::vector<AxisResult> axes;
    std::vector<double> rate(samples.size());
    for (const int a : allan_axes(o.axis)) {
        for (std::size_t i = 0; i < samples.size(); ++i)
            rate[i] = gyro ? samples[i].gyr[a] : samples[i].acc[a];
        AxisResult r{
            static_cast<char>('x' + a), imud::est::allan_deviation(rate, interval.dt_s), {}};
        r.noise = imud::est::allan_noise_terms(r.curve);
        axes.push_back(std::move(r));
    }
    if (o.json || g.json) {
        std::cout << allan_json(log, axes, samples.size(), interval.dt_s, o, u).dump(2) << "\n";
    } else {
        print_allan_text(log, axes, samples.size(), interval.dt_s, o, u);
    }
    if (!o.csv.empty()) write_allan_csv(o.csv, axes, u);
    if (o.plot.empty()) return;
    // The script reads the curve from a CSV: --csv's, else a temporary one next to the PNG.
    const std::string csv = o.csv.empty() || o.csv == "-" ? o.plot + ".curve.csv" : o.csv;
    if (csv != o.csv) write_allan_csv(csv, axes, u);
    const std::string title = fs::path(log.name).filename().string() + " (" + o.sensor + ")";
    try {
        run_plot_script(find_plot_script(o.plot_script, "IMUD_ALLAN_PLOT", "allan_plot.py"),
                        {csv, o.plot, title});
    } catch (...) {
        if (csv != o.csv) fs::remove(csv);
        throw;
    }
    if (csv != o.csv) fs::remove(csv);
}

}  // namespace

void register_allan(CLI::App& app, GlobalOptions& g) {
    auto o = std::make_shared<AllanOptions>();
    auto* cmd = app.add_subcommand(
        "allan",
        "overlapping Allan deviation of a still log per axis, with angle random walk N, bias "
        "instability B and rate random walk K read off the curve");
    cmd->add_option("log", o->in, "IMU log of a still sensor ('-' = stdin)")->required();
    cmd->add_option("--axis", o->axis, "x, y, z or all (default)")
        ->check(CLI::IsMember({"x", "y", "z", "all"}));
    cmd->add_option("--sensor", o->sensor, "gyro (default) or acc")
        ->check(CLI::IsMember({"gyro", "acc"}));
    cmd->add_option("--from", o->from_s, "first t_s of the log to use [s] (a still segment)");
    cmd->add_option("--to", o->to_s, "last t_s of the log to use [s]");
    cmd->add_option("--csv", o->csv, "write the curve: tau_s, adev per axis (deg/s or m/s^2)");
    cmd->add_option("--plot", o->plot, "write a log-log PNG of the curve (python3-matplotlib)");
    cmd->add_option("--plot-script", o->plot_script, "path of tools/allan_plot.py");
    cmd->add_flag("--json", o->json, "print JSON (for scripts)");
    cmd->callback([o, &g] { run_allan(*o, g); });
}

}  // namespace imuctl
