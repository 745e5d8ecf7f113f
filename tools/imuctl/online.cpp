#include "tools/imuctl/online.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "ipc/paths.hpp"

namespace imuctl {

std::unique_ptr<imud::ipc::Client> connect(const GlobalOptions& g) {
    std::string path = g.socket_path.empty() ? imud::ipc::default_socket_path() : g.socket_path;
    try {
        auto c = std::make_unique<imud::ipc::Client>(path);
        c->request("?VERSION;", "VERSION");  // also proves that a daemon answers
        return c;
    } catch (const std::exception& e) {
        throw Failure(
            kNoDaemon,
            std::string("cannot talk to imud: ") + e.what() +
                " (is imud running? --socket PATH or $IMUD_SOCKET selects another socket)");
    }
}

nlohmann::json ask(imud::ipc::Client& c, const std::string& request,
                   const std::string& expect_class) {
    try {
        return c.request(request, expect_class);
    } catch (const imud::ipc::Refused& e) {
        throw Failure(kRefused, e.what());
    } catch (const std::exception& e) {
        throw Failure(kNoDaemon, e.what());
    }
}

std::string pick_device(imud::ipc::Client& c, const std::string& wanted) {
    if (!wanted.empty()) return wanted;
    auto devs = ask(c, "?DEVICES;", "DEVICES")["devices"];
    if (devs.empty()) throw Failure(kRefused, "imud has no devices");
    if (devs.size() > 1) {
        std::string names;
        for (const auto& d : devs) names += " " + d.value("path", "");
        throw Failure(kUsage, "several devices; choose one with --device:" + names);
    }
    return devs[0].value("path", "");
}

std::string request_line(const std::string& name, const nlohmann::json& args) {
    if (args.empty()) return "?" + name + ";";
    return "?" + name + "=" + args.dump() + ";";
}

std::string raw_watch_request(const std::string& device) {
    return request_line("WATCH", {{"enable", true},
                                  {"device", device},
                                  {"raw", true},
                                  {"corrected", false},
                                  {"attitude", false},
                                  {"bias", false}});
}

std::string cell(const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_float()) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
        return buf;
    }
    if (v.is_null()) return "-";
    return v.dump();
}

void print_table(const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> width;
    for (const auto& r : rows)
        for (std::size_t i = 0; i < r.size(); ++i) {
            if (width.size() <= i) width.push_back(0);
            width[i] = std::max(width[i], r[i].size());
        }
    for (const auto& r : rows) {
        std::string line;
        for (std::size_t i = 0; i < r.size(); ++i) {
            line += r[i];
            if (i + 1 < r.size()) line += std::string(width[i] - r[i].size() + 2, ' ');
        }
        std::cout << line << "\n";
    }
}

}  // namespace imuctl
