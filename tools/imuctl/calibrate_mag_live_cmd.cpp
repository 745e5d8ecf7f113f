// imuctl calibrate mag [DEVICE] --live: raw magnetometer readings collected in chunks
// (?CALIBRATE sensor mag) while the user turns the device, the sphere's coverage shown, then
// the hard/soft-iron fit (est::fit_mag_calibration) stored and applied (?CALIBRATION mag).
#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/mag_calibration.hpp"
#include "tools/imuctl/calibrate_common.hpp"
#include "tools/imuctl/online.hpp"

namespace imuctl {
namespace {

struct MagLiveOptions {
    std::string device;
    bool live = false;
    double seconds = 30;
};

constexpr double kMagChunkSeconds = 1;
constexpr double kMinCoverage = 0.6;  // of the direction bins, or the fit is not trusted
constexpr std::size_t kMaxFitPoints = 6000;

// The 20 vertices of a dodecahedron: directions spread evenly over the sphere, the bins of
// the coverage.
std::array<Eigen::Vector3d, 20> direction_bins() {
    const double phi = (1 + std::sqrt(5.0)) / 2, inv = 1 / phi;
    std::array<Eigen::Vector3d, 20> b;
    int n = 0;
    for (int x : {-1, 1})
        for (int y : {-1, 1})
            for (int z : {-1, 1}) b[n++] = Eigen::Vector3d(x, y, z);
    for (int s : {-1, 1})
        for (int t : {-1, 1}) {
            b[n++] = Eigen::Vector3d(0, s * inv, t * phi);
            b[n++] = Eigen::Vector3d(s * inv, t * phi, 0);
            b[n++] = Eigen::Vector3d(s * phi, 0, t * inv);
        }
    for (auto& v : b) v.normalize();
    return b;
}

// Fraction of the bins hit by the readings' directions about the box centre (the hard iron,
// roughly, before any fit).
double coverage(const std::vector<Eigen::Vector3d>& pts) {
    if (pts.size() < 2) return 0;
    Eigen::Vector3d lo = pts[0], hi = pts[0];
    for (const auto& p : pts) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d centre = (lo + hi) / 2;
    static const auto bins = direction_bins();
    std::array<bool, 20> hit{};
    for (const auto& p : pts) {
        const Eigen::Vector3d d = p - centre;
        if (d.norm() == 0) continue;
        int best = 0;
        for (int i = 1; i < 20; ++i)
            if (bins[static_cast<std::size_t>(i)].dot(d) >
                bins[static_cast<std::size_t>(best)].dot(d))
                best = i;
        hit[static_cast<std::size_t>(best)] = true;
    }
    int n = 0;
    for (bool h : hit) n += h ? 1 : 0;
    return n / 20.0;
}

nlohmann::json mag_json(const imud::est::MagCalibration& m) {
    nlohmann::json soft = nlohmann::json::array();
    for (int r = 0; r < 3; ++r)
        soft.push_back({m.soft_iron(r, 0), m.soft_iron(r, 1), m.soft_iron(r, 2)});
    return {{"hard_iron", {m.offset(0), m.offset(1), m.offset(2)}},
            {"soft_iron", soft},
            {"residual", m.residual_ut},
            {"field_ut", m.field_ut}};
}

std::vector<Eigen::Vector3d> collect_mag(imud::ipc::Client& c, const std::string& dev,
                                         double seconds, double& cov) {
    std::vector<Eigen::Vector3d> pts;
    const auto req = request_line(
        "CALIBRATE", {{"device", dev}, {"sensor", "mag"}, {"seconds", kMagChunkSeconds}});
    for (double t = 0; t < seconds; t += kMagChunkSeconds) {
        const auto r = ask_long(c, req, "CALIBRATE", kMagChunkSeconds);
        for (const auto& p : r["mag"])
            pts.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
        cov = coverage(pts);
        progress((t + kMagChunkSeconds) / seconds,
                 "coverage " + std::to_string(static_cast<int>(cov * 20 + 0.5)) + "/20 directions");
    }
    progress_done();
    return pts;
}

void run_mag_live(const GlobalOptions& g, const MagLiveOptions& o) {
    if (!o.live)
        throw Failure(kUsage,
                      "imuctl calibrate mag needs --live (turn the device while imud collects); "
                      "for a log file use imuctl calibrate-mag FILE");
    auto c = connect(g);
    const std::string dev = pick_device(*c, o.device);
    std::cerr << "turn " << dev << " slowly through every direction for " << o.seconds << " s...\n";
    double cov = 0;
    std::vector<Eigen::Vector3d> pts = collect_mag(*c, dev, o.seconds, cov);
    if (pts.empty()) throw Failure(kRefused, dev + " sent no magnetometer readings");
    if (cov < kMinCoverage)
        throw Failure(kRefused, "only " + std::to_string(static_cast<int>(cov * 20 + 0.5)) +
                                    "/20 directions covered; turn it through more of the sphere "
                                    "(--seconds for longer)");
    if (pts.size() > kMaxFitPoints) {  // evenly thinned: the fit's cost is linear anyway
        std::vector<Eigen::Vector3d> thin;
        for (std::size_t i = 0; i < kMaxFitPoints; ++i)
            thin.push_back(pts[i * pts.size() / kMaxFitPoints]);
        pts.swap(thin);
    }
    std::string why;
    const auto fit = imud::est::fit_mag_calibration(pts, &why);
    if (!fit) throw Failure(kRefused, "magnetometer fit refused: " + why);
    if (!(fit->field_ut > 1 && fit->field_ut < 1000) || fit->residual_ut > 0.1 * fit->field_ut)
        throw Failure(kRefused, "implausible fit (field " + std::to_string(fit->field_ut) +
                                    " µT, residual " + std::to_string(fit->residual_ut) +
                                    " µT): was it disturbed, or not turned?");
    const auto stored =
        ask_long(*c, request_line("CALIBRATION", {{"device", dev}, {"mag", mag_json(*fit)}}),
                 "CALIBRATION", 0);
    if (g.json) {
        nlohmann::json out = stored;
        out["coverage"] = cov;
        out["points"] = pts.size();
        std::cout << out.dump() << "\n";
        return;
    }
    std::cout << "magnetometer of " << dev << ": hard iron "
              << vec_text(mag_json(*fit)["hard_iron"], 2) << " µT, field " << fit->field_ut
              << " µT, residual " << fit->residual_ut << " µT, coverage "
              << static_cast<int>(cov * 20 + 0.5) << "/20 directions, " << pts.size()
              << " readings; stored"
              << (stored.value("mag_overridden", false)
                      ? ", but not applied: imud.conf sets mag_hard_*/mag_soft_*"
                      : " and applied")
              << "\n";
}

}  // namespace

void register_calibrate_mag_live(CLI::App& parent, GlobalOptions& g) {
    auto* cmd = parent.add_subcommand(
        "mag", "hard/soft-iron calibration while you turn the device (--live); stored and applied");
    auto o = std::make_shared<MagLiveOptions>();
    cmd->add_option("device", o->device, "device (default: the only one)");
    cmd->add_flag("--live", o->live, "collect from the running device (the only mode)");
    cmd->add_option("--seconds", o->seconds, "collection time (default 30)")
        ->check(CLI::Range(2.0, 600.0));
    cmd->callback([&g, o] { run_mag_live(g, *o); });
}

}  // namespace imuctl
