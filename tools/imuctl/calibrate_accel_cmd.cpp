// imuctl calibrate accel [DEVICE]: the guided six-position calibration. The daemon sends short
// chunks of raw accelerometer data (?CALIBRATE sensor accel); this side says which face to put
// down, waits for a still pose on a face not done yet, fits (est::fit_accel_calibration) and
// stores the result (?CALIBRATION accel).
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "devices/units.hpp"
#include "estimator/accel_calibration.hpp"
#include "tools/imuctl/calibrate_common.hpp"
#include "tools/imuctl/online.hpp"

namespace imuctl {
namespace {

struct AccelOptions {
    std::string device;
    bool yes = false;
    double pose_seconds = 3;
    double timeout = 300;
    int extra_poses = 0;
};

constexpr double kChunkSeconds = 0.5;
constexpr double kPoseDrift = 0.1;  // [m/s²] chunk means of one pose agree this well
constexpr double kOnFace = 0.9;     // |cos| to the nearest axis: no more than ~25° off a face

const char* face_name(int face) {
    static const char* names[7] = {"+Z up", "-Z up", "+X up",     "-X up",
                                   "+Y up", "-Y up", "extra pose"};
    return names[face];
}

// The face whose axis points up, from a reading at rest (+g along the up axis), or -1.
int face_of(const Eigen::Vector3d& acc) {
    if (!(acc.norm() > 1)) return -1;  // no gravity to speak of (or not finite)
    const Eigen::Vector3d u = acc.normalized();
    int axis = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(u(i)) > std::fabs(u(axis))) axis = i;
    if (std::fabs(u(axis)) < kOnFace) return -1;
    const int base = axis == 2 ? 0 : (axis == 0 ? 2 : 4);
    return base + (u(axis) > 0 ? 0 : 1);
}

Eigen::Vector3d vec3(const nlohmann::json& j) {
    return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

constexpr int kFreePose = 6;                // an extra pose, any orientation
constexpr double kMinPoseAngleCos = 0.866;  // extra poses: at least 30° from every earlier one

// Why this still reading cannot be (part of) the next pose; "" when it can. `f` receives its
// face (kFreePose for an extra pose).
std::string pose_problem(const Eigen::Vector3d& mean, bool extra, const std::vector<bool>& done,
                         const std::vector<Eigen::Vector3d>& poses, int& f) {
    if (!(mean.norm() > 1)) return "no gravity in the reading";
    if (extra) {
        f = kFreePose;
        for (const auto& p : poses)
            if (p.normalized().dot(mean.normalized()) > kMinPoseAngleCos)
                return "too close to an earlier pose: tilt it further";
        return "";
    }
    f = face_of(mean);
    if (f < 0) return "not on a face";
    if (done[static_cast<std::size_t>(f)]) return std::string(face_name(f)) + " is done: turn it";
    return "";
}

// Collects chunks until `pose_seconds` of one still pose: on a face not in `done`, or with
// `extra` any orientation 30° from the earlier `poses`.
std::pair<int, Eigen::Vector3d> collect_pose(imud::ipc::Client& c, const AccelOptions& o,
                                             const std::string& dev, const std::vector<bool>& done,
                                             const std::vector<Eigen::Vector3d>& poses, bool extra,
                                             double& time_left) {
    const int needed = static_cast<int>(std::ceil(o.pose_seconds / kChunkSeconds));
    std::vector<Eigen::Vector3d> chunks;
    int face = -1;
    const auto req = request_line(
        "CALIBRATE", {{"device", dev}, {"sensor", "accel"}, {"seconds", kChunkSeconds}});
    while (time_left > 0) {
        const auto r = ask_long(c, req, "CALIBRATE", kChunkSeconds);
        time_left -= kChunkSeconds;
        const Eigen::Vector3d mean = vec3(r["acc_mean"]);
        int f = -1;
        std::string note = r.value("still", false) ? pose_problem(mean, extra, done, poses, f)
                                                   : "moving: hold it still";
        if (note.empty() && !chunks.empty() &&
            (f != face || (mean - chunks.front()).norm() > kPoseDrift))
            note = "it moved";
        if (!note.empty()) {
            chunks.clear();
            progress(0, note);
            continue;
        }
        face = f;
        chunks.push_back(mean);
        progress(static_cast<double>(chunks.size()) / needed, face_name(f));
        if (static_cast<int>(chunks.size()) >= needed) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            for (const auto& m : chunks) sum += m;
            progress_done();
            return {face, sum / static_cast<double>(chunks.size())};
        }
    }
    progress_done();
    throw Failure(kRefused, "no still pose on a new face within --timeout");
}

nlohmann::json fit_json(const imud::est::AccelCalibration& fit) {
    auto v = [](const Eigen::Vector3d& x) { return nlohmann::json::array({x(0), x(1), x(2)}); };
    nlohmann::json j = {{"offset", v(fit.offset)},
                        {"scale", v(fit.sensitivity.diagonal())},
                        {"residual", fit.residual},
                        {"error_before", fit.error_before}};
    if (fit.cross_axis) {
        nlohmann::json rows = nlohmann::json::array();
        for (int r = 0; r < 3; ++r) {
            nlohmann::json row = nlohmann::json::array();
            for (int k = 0; k < 3; ++k) row.push_back(r == k ? 0.0 : fit.sensitivity(r, k));
            rows.push_back(row);
        }
        j["cross"] = rows;
    }
    return j;
}

void run_accel(const GlobalOptions& g, const AccelOptions& o) {
    auto c = connect(g);
    const std::string dev = pick_device(*c, o.device);
    const bool human = interactive(o.yes);
    std::vector<bool> done(6, false);
    std::vector<Eigen::Vector3d> poses;
    double time_left = o.timeout;
    const int total = 6 + o.extra_poses;
    for (int k = 0; k < total; ++k) {
        const bool extra = k >= 6;
        int next = 0;
        while (!extra && done[static_cast<std::size_t>(next)]) ++next;
        std::cerr << "pose " << k + 1 << "/" << total << ": put " << dev << " down "
                  << (extra
                          ? "tilted, at least 30 deg from every earlier pose,"
                          : std::string("with ") + face_name(next) + " (or any face not done yet)")
                  << " and keep it still";
        if (human) {
            std::cerr << "; press Enter when it lies still";
            std::string line;
            std::getline(std::cin, line);
        } else {
            std::cerr << "\n";
        }
        const auto [face, mean] = collect_pose(*c, o, dev, done, poses, extra, time_left);
        if (!extra) done[static_cast<std::size_t>(face)] = true;
        poses.push_back(mean);
        std::cerr << "  " << face_name(face) << ": " << mean.x() << ", " << mean.y() << ", "
                  << mean.z() << " m/s²\n";
    }
    std::string why;
    const auto fit =
        imud::est::fit_accel_calibration(poses, imud::kStandardGravity, /*try_cross=*/true, &why);
    if (!fit) throw Failure(kRefused, "accelerometer fit refused: " + why);
    const auto stored =
        ask_long(*c, request_line("CALIBRATION", {{"device", dev}, {"accel", fit_json(*fit)}}),
                 "CALIBRATION", 0);
    if (g.json) {
        std::cout << stored.dump() << "\n";
        return;
    }
    // Six poses fit six unknowns exactly: the fit's own residual says little. The pose the
    // device is in now, raw and corrected, does.
    const auto now =
        ask_long(*c,
                 request_line("CALIBRATE",
                              {{"device", dev}, {"sensor", "accel"}, {"seconds", kChunkSeconds}}),
                 "CALIBRATE", kChunkSeconds);
    const Eigen::Vector3d raw = vec3(now["acc_mean"]);
    const double before = std::fabs(raw.norm() - imud::kStandardGravity);
    const double after =
        std::fabs(imud::est::apply_accel_calibration(*fit, raw).norm() - imud::kStandardGravity);
    const auto& a = stored["calibration"]["accel"];
    std::cout << "accelerometer of " << dev << ": offset " << vec_text(a["offset"], 4)
              << " m/s², scale " << vec_text(a["scale"], 5)
              << (fit->cross_axis ? ", with cross-axis terms" : "") << "\n"
              << "|g| error over the poses: " << fit->error_before << " m/s² before, "
              << fit->residual << " m/s² after the fit\n"
              << "|g| error now: " << before << " m/s² raw, " << after
              << " m/s² calibrated; stored and applied\n";
}

}  // namespace

void register_calibrate_accel(CLI::App& parent, GlobalOptions& g) {
    auto* cmd = parent.add_subcommand(
        "accel", "guided six-position accelerometer calibration; stored and applied");
    auto o = std::make_shared<AccelOptions>();
    cmd->add_option("device", o->device, "device (default: the only one)");
    cmd->add_flag("-y,--yes", o->yes,
                  "do not wait for Enter: take each new still pose as it comes (the default "
                  "when stdin is not a terminal)");
    cmd->add_option("--pose-seconds", o->pose_seconds, "still time per pose (default 3)")
        ->check(CLI::Range(0.5, 60.0));
    cmd->add_option("--extra-poses", o->extra_poses,
                    "still poses in any orientation after the six faces; with 4 or more, "
                    "cross-axis terms are fitted too when well conditioned (default 0)")
        ->check(CLI::Range(0, 30));
    cmd->add_option("--timeout", o->timeout, "give up after this many seconds (default 300)")
        ->check(CLI::Range(1.0, 3600.0));
    cmd->callback([&g, o] { run_accel(g, *o); });
}

}  // namespace imuctl
