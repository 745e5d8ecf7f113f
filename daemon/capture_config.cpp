#include "daemon/capture_config.hpp"

#include <algorithm>
#include <filesystem>

#include "daemon/config.hpp"
#include "daemon/config_values.hpp"

namespace imud {

namespace capcv = config_values;

bool CaptureConfig::wants(const std::string& device) const {
    return devices.empty() || std::find(devices.begin(), devices.end(), device) != devices.end();
}

std::string capture_dir_argument(const std::string& dir) {
    if (dir.empty()) throw ConfigError("--capture: expected a directory");
    std::error_code ec;
    const auto abs = std::filesystem::absolute(dir, ec);
    return ec ? dir : abs.lexically_normal().string();
}

CaptureConfig parse_capture_config(const std::string& source, const toml::node& n) {
    const toml::table* t = n.as_table();
    if (!t) capcv::fail(source, n, "capture", "expected a table: [capture]");
    capcv::check_keys(source, *t, "capture.",
                      {"dir", "max_bytes", "max_files", "devices", "compress"});
    CaptureConfig c;
    const toml::node* dir = t->get("dir");
    if (!dir) capcv::fail(source, n, "capture", "expected dir = \"/var/lib/imud/capture\"");
    c.dir = capcv::get_string(source, *dir, "capture.dir");
    if (c.dir.empty() || c.dir.front() != '/')
        capcv::fail(source, *dir, "capture.dir",
                    "'" + c.dir + "': expected an absolute path, e.g. \"/var/lib/imud/capture\"");
    if (const toml::node* v = t->get("max_bytes"))
        c.max_bytes = capcv::get_count(source, *v, "capture.max_bytes",
                                       static_cast<std::int64_t>(CaptureConfig::kMinBytes),
                                       static_cast<std::int64_t>(CaptureConfig::kMaxBytes));
    if (const toml::node* v = t->get("max_files"))
        c.max_files = capcv::get_count(source, *v, "capture.max_files", 0, 1000000);
    if (const toml::node* v = t->get("compress")) {
        const std::string how = capcv::get_string(source, *v, "capture.compress");
        if (how != "gzip" && how != "none")
            capcv::fail(source, *v, "capture.compress",
                        "'" + how + "': expected \"gzip\" or \"none\"");
        c.gzip = how == "gzip";
    }
    if (const toml::node* v = t->get("devices")) {
        const toml::array* a = v->as_array();
        if (!a) capcv::fail(source, *v, "capture.devices", "expected a list of device names");
        for (const auto& e : *a) {
            std::string name = capcv::get_string(source, e, "capture.devices");
            if (name.empty()) capcv::fail(source, e, "capture.devices", "empty device name");
            c.devices.push_back(std::move(name));
        }
    }
    return c;
}

}  // namespace imud
