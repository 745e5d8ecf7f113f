#include "daemon/capture_request.hpp"

#include <filesystem>
#include <stdexcept>

#include "daemon/log.hpp"
#include "daemon/privileges.hpp"
#include "ipc/messages.hpp"

namespace imud {
namespace {

using nlohmann::json;

std::uint64_t capture_count_arg(const json& args, const char* key, std::uint64_t min,
                                std::uint64_t max) {
    const json& v = args.at(key);
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() < min || v.get<std::uint64_t>() > max)
        throw std::invalid_argument(std::string("?CAPTURE: \"") + key +
                                    "\" must be a whole number in [" + std::to_string(min) + ", " +
                                    std::to_string(max) + "]");
    return v.get<std::uint64_t>();
}

CaptureConfig start_config(const Capture& capture, const json& args) {
    CaptureConfig cfg = capture.config();
    if (args.contains("dir")) {
        const json& d = args["dir"];
        if (!d.is_string() || d.get<std::string>().empty() || d.get<std::string>().front() != '/')
            throw std::invalid_argument("?CAPTURE: \"dir\" must be an absolute path");
        cfg.dir = d.get<std::string>();
    }
    if (args.contains("devices")) {
        const json& a = args["devices"];
        if (!a.is_array()) throw std::invalid_argument("?CAPTURE: \"devices\" must be a list");
        cfg.devices.clear();
        for (const auto& e : a) {
            if (!e.is_string() || e.get<std::string>().empty())
                throw std::invalid_argument("?CAPTURE: \"devices\" must be device names");
            cfg.devices.push_back(e.get<std::string>());
        }
    }
    if (args.contains("max_bytes"))
        cfg.max_bytes = capture_count_arg(args, "max_bytes", CaptureConfig::kMinBytes,
                                          CaptureConfig::kMaxBytes);
    if (args.contains("max_files"))
        cfg.max_files = capture_count_arg(args, "max_files", 0, 1000000);
    if (!cfg.enabled())
        throw std::invalid_argument(
            "?CAPTURE: no capture directory configured; give \"dir\" (imuctl capture start "
            "--dir DIR)");
    return cfg;
}

}  // namespace

json capture_json(const Capture& capture) {
    const CaptureConfig cfg = capture.config();
    json devices = json::array();
    for (const auto& [name, st] : capture.stats()) {
        json d = {{"device", name},    {"state", st.state},     {"file", st.file},
                  {"bytes", st.bytes}, {"records", st.records}, {"dropped", st.dropped},
                  {"files", st.files}};
        if (!st.error.empty()) d["error"] = st.error;
        devices.push_back(std::move(d));
    }
    return {{"class", "CAPTURE"},         {"active", capture.running()}, {"dir", cfg.dir},
            {"max_bytes", cfg.max_bytes}, {"max_files", cfg.max_files},  {"only", cfg.devices},
            {"devices", devices}};
}

std::string capture_request(Capture* capture, const json& args) {
    if (!capture) throw std::invalid_argument("?CAPTURE is not available in this daemon");
    for (auto it = args.begin(); it != args.end(); ++it)
        if (it.key() != "action" && it.key() != "dir" && it.key() != "devices" &&
            it.key() != "max_bytes" && it.key() != "max_files")
            throw std::invalid_argument("?CAPTURE: unknown key \"" + it.key() + "\"");
    const json action = args.value("action", json("status"));
    if (!action.is_string())
        throw std::invalid_argument(
            "?CAPTURE: \"action\" must be \"start\", \"stop\" or \"status\"");
    const std::string a = action.get<std::string>();
    if (a != "start" && args.size() > (args.contains("action") ? 1u : 0u))
        throw std::invalid_argument("?CAPTURE: only \"start\" takes settings");
    if (a == "start") {
        const CaptureConfig cfg = start_config(*capture, args);
        capture->start(cfg);
        log::info("capture started in " + cfg.dir);
    } else if (a == "stop") {
        if (capture->running()) log::info("capture stopped");
        capture->stop();
    } else if (a != "status") {
        throw std::invalid_argument(
            "?CAPTURE: \"action\" must be \"start\", \"stop\" or \"status\"");
    }
    return ipc::json_line(capture_json(*capture));
}

bool capture_later(Capture* capture, DeviceOpener& opener, const json& args,
                   const ipc::Reply& reply) {
    auto answer = [capture, args, reply] {
        try {
            reply({capture_request(capture, args)});
        } catch (const std::exception& e) {
            reply({ipc::encode_error(e.what())});
        }
    };
    const json action = args.is_object() ? args.value("action", json("status")) : json();
    if (!capture || action == "status" || (action != "start" && action != "stop")) {
        answer();  // no waiting: status, or an error at once
        return true;
    }
    if (!opener.post(answer))
        reply(
            {ipc::encode_error("?CAPTURE: imud is stopping, or too many requests are queued; "
                               "try again")});
    return true;
}

void prepare_capture(Capture& capture, const CaptureConfig& cfg, const std::string& user) {
    capture.set_defaults(cfg);
    if (!cfg.enabled()) return;
    std::error_code ec;
    std::filesystem::create_directories(cfg.dir, ec);
    try {
        if (!ec) give_directory_to(user, cfg.dir);
    } catch (const std::exception& e) {
        log::warn("capture: " + std::string(e.what()));  // start() says whether it can write
    }
}

void start_configured_capture(Capture& capture, const CaptureConfig& cfg) {
    if (!cfg.enabled()) return;
    try {
        capture.start(cfg);
        log::info("capturing raw samples to " + cfg.dir);
    } catch (const std::exception& e) {
        log::error(std::string(e.what()) + "; running without capture");
    }
}

}  // namespace imud
