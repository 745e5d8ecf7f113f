// imuctl capture start|stop|status: the daemon's flight recorder at run time (?CAPTURE).
#include <filesystem>
#include <iostream>
#include <memory>

#include "tools/imuctl/online.hpp"

namespace imuctl {
namespace {

void print_capture(const nlohmann::json& reply, const GlobalOptions& g) {
    if (g.json) {
        std::cout << reply.dump() << "\n";
        return;
    }
    const bool active = reply.value("active", false);
    std::cout << "capture " << (active ? "on" : "off");
    if (!reply.value("dir", std::string()).empty())
        std::cout << (active ? ", in " : " (last dir ") << cell(reply["dir"])
                  << (active ? "" : ")");
    std::cout << "\n";
    const auto& devices = reply["devices"];
    if (!devices.is_array() || devices.empty()) return;
    std::vector<std::vector<std::string>> rows{
        {"DEVICE", "STATE", "FILE", "BYTES", "RECORDS", "DROPPED"}};
    for (const auto& d : devices) {
        std::string state = cell(d["state"]);
        if (d.contains("error")) state += " (" + cell(d["error"]) + ")";
        rows.push_back({cell(d["device"]), state, cell(d["file"]), cell(d["bytes"]),
                        cell(d["records"]), cell(d["dropped"])});
    }
    print_table(rows);
}

}  // namespace

void register_capture(CLI::App& app, GlobalOptions& g) {
    struct Opts {
        std::string dir;
        std::vector<std::string> devices;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand(
        "capture", "the daemon's flight recorder: every raw sample to rotating files (privileged)");
    cmd->require_subcommand(1);
    auto* start = cmd->add_subcommand("start", "start capturing (all devices, or those named)");
    start->add_option("--dir", o->dir, "folder for the files (default: [capture] dir)");
    start->add_option("device", o->devices, "device names (default: every device)");
    start->callback([&g, o] {
        nlohmann::json args{{"action", "start"}};
        if (!o->dir.empty()) args["dir"] = std::filesystem::absolute(o->dir).lexically_normal();
        args["devices"] = o->devices;  // none named: every device (not the last start's)
        auto c = connect(g);
        print_capture(ask(*c, request_line("CAPTURE", args), "CAPTURE"), g);
    });
    cmd->add_subcommand("stop", "stop capturing (the files are closed)")->callback([&g] {
        auto c = connect(g);
        print_capture(ask(*c, request_line("CAPTURE", {{"action", "stop"}}), "CAPTURE"), g);
    });
    cmd->add_subcommand("status", "per device: file, bytes, records written, dropped")
        ->callback([&g] {
            auto c = connect(g);
            print_capture(ask(*c, request_line("CAPTURE", {{"action", "status"}}), "CAPTURE"), g);
        });
}

}  // namespace imuctl
