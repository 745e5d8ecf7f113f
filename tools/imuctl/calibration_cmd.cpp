// imuctl calibration [DEVICE] [--reset [--sensor S]]: what the daemon has stored for a device
// (?CALIBRATION, privileged), or forget it.
#include <iostream>
#include <memory>

#include "tools/imuctl/calibrate_common.hpp"
#include "tools/imuctl/online.hpp"

namespace imuctl {
namespace {

std::string when(const nlohmann::json& o) {
    const std::string t = o.value("time", "");
    return t.empty() ? "" : "  (" + t + ")";
}

void print_calibration(const nlohmann::json& r) {
    const auto& cal = r["calibration"];
    std::cout << "device " << r.value("device", "") << " (stable id " << r.value("stable_id", "")
              << ")\n";
    if (cal.contains("gyro")) {
        const auto& g = cal["gyro"];
        std::cout << "gyro   bias " << vec_text(g["bias"], 4) << " deg/s, σ "
                  << vec_text(g["sigma"], 4) << " deg/s" << when(g) << "\n";
    } else {
        std::cout << "gyro   not calibrated\n";
    }
    if (cal.contains("accel")) {
        const auto& a = cal["accel"];
        std::cout << "accel  offset " << vec_text(a["offset"], 4) << " m/s², scale "
                  << vec_text(a["scale"], 5) << (a.contains("cross") ? ", with cross-axis" : "")
                  << "; |g| error " << cell(a["error_before"]) << " → " << cell(a["residual"])
                  << " m/s²" << when(a) << "\n";
    } else {
        std::cout << "accel  not calibrated\n";
    }
    if (cal.contains("mag")) {
        const auto& m = cal["mag"];
        std::cout << "mag    hard iron " << vec_text(m["hard_iron"], 2) << " µT, field "
                  << cell(m["field_ut"]) << " µT, residual " << cell(m["residual"]) << " µT"
                  << when(m)
                  << (r.value("mag_overridden", false) ? "  [not applied: imud.conf sets mag_*]"
                                                       : "")
                  << "\n";
    } else {
        std::cout << "mag    not calibrated"
                  << (r.value("mag_overridden", false) ? " (imud.conf sets mag_*)" : "") << "\n";
    }
}

}  // namespace

void register_calibration(CLI::App& app, GlobalOptions& g) {
    auto* cmd = app.add_subcommand("calibration",
                                   "show the calibration imud stored for a device, or --reset it "
                                   "(privileged)");
    auto device = std::make_shared<std::string>();
    auto reset = std::make_shared<bool>(false);
    auto sensor = std::make_shared<std::string>();
    cmd->add_option("device", *device, "device (default: the only one)");
    cmd->add_flag("--reset", *reset, "forget the stored calibration");
    cmd->add_option("--sensor", *sensor, "with --reset: only this one")
        ->check(CLI::IsMember({"gyro", "accel", "mag"}));
    cmd->callback([&g, device, reset, sensor] {
        auto c = connect(g);
        nlohmann::json args = {{"device", pick_device(*c, *device)}};
        if (!sensor->empty() && !*reset) throw Failure(kUsage, "--sensor goes with --reset");
        if (*reset) args["reset"] = true;
        if (!sensor->empty()) args["sensor"] = *sensor;
        const auto r = ask_long(*c, request_line("CALIBRATION", args), "CALIBRATION", 0);
        if (g.json)
            std::cout << r.dump() << "\n";
        else
            print_calibration(r);
    });
}

}  // namespace imuctl
