// imuctl calibrate gyro|accel|mag: calibration in the running daemon, stored per device
// (?CALIBRATE, ?CALIBRATION; imud-protocol(7)). Gyro here; accel and mag in their own files.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "tools/imuctl/calibrate_common.hpp"
#include "tools/imuctl/online.hpp"

namespace imuctl {

nlohmann::json ask_long(imud::ipc::Client& c, const std::string& request,
                        const std::string& expect_class, double seconds) {
    const auto timeout = std::chrono::milliseconds(static_cast<long>(seconds * 1000) + 5000);
    try {
        return c.request(request, expect_class, timeout);
    } catch (const imud::ipc::Refused& e) {
        throw Failure(kRefused, e.what());
    } catch (const std::exception& e) {
        throw Failure(kNoDaemon, e.what());
    }
}

void progress(double fraction, const std::string& note) {
    if (!isatty(STDERR_FILENO)) return;
    constexpr int kWidth = 30;
    const double f = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
    const int filled = static_cast<int>(f * kWidth + 0.5);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar += std::string(static_cast<std::size_t>(kWidth - filled), '.');
    std::fprintf(stderr, "\r[%s] %3d %%  %-40s", bar.c_str(), static_cast<int>(f * 100 + 0.5),
                 note.c_str());
    std::fflush(stderr);
}

void progress_done() {
    if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
}

bool interactive(bool yes) { return !yes && isatty(STDIN_FILENO); }

std::string vec_text(const nlohmann::json& v, int decimals) {
    std::string out;
    for (const auto& x : v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.*f", decimals, x.get<double>());
        out += (out.empty() ? "" : ", ") + std::string(buf);
    }
    return out;
}

void register_calibrate_gyro(CLI::App& parent, GlobalOptions& g) {
    auto* cmd = parent.add_subcommand(
        "gyro", "measure the gyro bias over a rest of S seconds; stored and applied");
    auto device = std::make_shared<std::string>();
    auto seconds = std::make_shared<double>(5.0);
    cmd->add_option("device", *device, "device (default: the only one)");
    cmd->add_option("--seconds", *seconds, "length of the rest (default 5)")
        ->check(CLI::Range(0.1, 600.0));
    cmd->callback([&g, device, seconds] {
        auto c = connect(g);
        const std::string dev = pick_device(*c, *device);
        if (!g.json) std::cerr << "keep " << dev << " still for " << *seconds << " s...\n";
        const auto r = ask_long(
            *c,
            request_line("CALIBRATE", {{"device", dev}, {"sensor", "gyro"}, {"seconds", *seconds}}),
            "CALIBRATE", *seconds);
        if (g.json) {
            std::cout << r.dump() << "\n";
            return;
        }
        std::cout << "gyro bias of " << dev << ": " << vec_text(r["bias"], 4) << " deg/s (σ "
                  << vec_text(r["sigma"], 4) << " deg/s, " << r.value("samples", 0)
                  << " samples); stored, and set as the estimator's bias\n";
    });
}

void register_calibrate(CLI::App& app, GlobalOptions& g) {
    auto* cmd = app.add_subcommand(
        "calibrate", "calibrate a device in the running daemon: gyro, accel, mag (privileged)");
    cmd->require_subcommand(1);
    register_calibrate_gyro(*cmd, g);
    register_calibrate_accel(*cmd, g);
    register_calibrate_mag_live(*cmd, g);
}

}  // namespace imuctl
