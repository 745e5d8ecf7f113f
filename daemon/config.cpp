#include "daemon/config.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "daemon/config_values.hpp"
#include "daemon/mount_config.hpp"
#include "devices/format_number.hpp"
#include "estimator/params.hpp"

namespace imud {
namespace {

using namespace config_values;

// Estimator parameters are validated here, against the estimator's own table, so that a
// typo or an out-of-range value is reported with its line rather than at device start.
std::map<std::string, std::string> parse_estimator(const std::string& source, const toml::node& n,
                                                   const std::string& prefix) {
    const toml::table* t = n.as_table();
    if (!t) fail(source, n, prefix, "expected a table");
    std::map<std::string, std::string> out;
    est::Params probe;
    for (const auto& [k, v] : *t) {
        std::string key(k.str());
        std::string text;
        if (auto s = v.value_exact<std::string>())
            text = *s;
        else if (auto b = v.value_exact<bool>())
            text = *b ? "true" : "false";
        else if (auto i = v.value_exact<int64_t>())
            text = std::to_string(*i);
        else if (auto d = v.value_exact<double>()) {
            std::ostringstream os;
            os.precision(17);
            os << *d;
            text = os.str();
        } else
            fail(source, v, prefix + "." + key, "expected a string, number or boolean");
        if (auto err = est::set_param(probe, key, text)) fail(source, v, prefix + "." + key, *err);
        out[key] = text;
    }
    return out;
}

// ids = ["054c:0ce6", "1209:0001"]; a single string with a list is taken too.
UsbConfig parse_usb(const std::string& source, const toml::node& n) {
    const toml::table* t = n.as_table();
    if (!t) fail(source, n, "usb", "expected a table: [usb]");
    check_keys(source, *t, "usb.", {"ids", "hotplug"});
    UsbConfig u;
    if (auto* h = t->get("hotplug")) {
        auto b = h->value_exact<bool>();
        if (!b) fail(source, *h, "usb.hotplug", "expected true or false");
        u.hotplug = *b;
    }
    if (auto* ids = t->get("ids")) {
        std::vector<const toml::node*> items;
        if (const toml::array* a = ids->as_array())
            for (const auto& e : *a) items.push_back(&e);
        else
            items.push_back(ids);
        for (const toml::node* e : items) {
            const std::string text = get_string(source, *e, "usb.ids");
            try {
                for (const auto& id : usb::parse_usb_ids(text)) u.ids.push_back(id);
            } catch (const std::invalid_argument& err) {
                fail(source, *e, "usb.ids", err.what());
            }
        }
    }
    return u;
}

}  // namespace

Config parse_config(const std::string& text, const std::string& source) {
    toml::table root;
    try {
        root = toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        std::ostringstream os;
        os << source << ':' << e.source().begin.line << ':' << e.source().begin.column << ": "
           << e.description();
        throw ConfigError(os.str());
    }
    check_keys(
        source, root, "",
        {"socket", "state_dir", "group", "user", "save_interval_s", "queue_capacity",
         "client_buffer_kib", "max_clients", "max_clients_per_uid", "first_request_timeout_s",
         "estimator", "device", "usb", "nmea", "mqtt", "gpsd", "position", "capture"});
    Config c;
    if (auto* n = root.get("socket")) c.socket_path = get_string(source, *n, "socket");
    if (auto* n = root.get("state_dir")) c.state_dir = get_string(source, *n, "state_dir");
    if (auto* n = root.get("group")) c.group = get_string(source, *n, "group");
    if (auto* n = root.get("user")) c.user = get_string(source, *n, "user");
    if (auto* n = root.get("save_interval_s"))
        c.save_interval_s = get_number(source, *n, "save_interval_s", 0.1, 86400);
    if (auto* n = root.get("queue_capacity"))
        c.queue_capacity = get_count(source, *n, "queue_capacity", 64, 1 << 22);
    if (auto* n = root.get("client_buffer_kib"))
        c.client_buffer_kib = get_count(source, *n, "client_buffer_kib", 4, 65536);
    if (auto* n = root.get("max_clients"))
        c.max_clients = get_count(source, *n, "max_clients", 1, 65536);
    if (auto* n = root.get("max_clients_per_uid")) {
        c.max_clients_per_uid = get_count(source, *n, "max_clients_per_uid", 0, 65536);
        if (c.max_clients_per_uid > c.max_clients)
            fail(source, *n, "max_clients_per_uid",
                 "larger than max_clients (" + std::to_string(c.max_clients) + ")");
    } else {
        c.max_clients_per_uid = std::min(c.max_clients_per_uid, c.max_clients);
    }
    if (auto* n = root.get("first_request_timeout_s"))
        c.first_request_timeout_s = get_number(source, *n, "first_request_timeout_s", 0, 86400);
    if (auto* n = root.get("estimator")) c.estimator = parse_estimator(source, *n, "estimator");
    if (auto* n = root.get("usb")) c.usb = parse_usb(source, *n);
    if (auto* n = root.get("nmea")) c.nmea = parse_nmea_config(source, *n);
    if (auto* n = root.get("mqtt")) c.mqtt = parse_mqtt_config(source, *n);
    if (auto* n = root.get("gpsd")) c.gpsd = parse_gpsd_config(source, *n);
    if (auto* n = root.get("position")) c.position = parse_position_config(source, *n);
    if (auto* n = root.get("capture")) c.capture = parse_capture_config(source, *n);
    if (auto* n = root.get("device")) {
        const toml::array* arr = n->as_array();
        if (!arr) fail(source, *n, "device", "expected an array of tables: [[device]]");
        for (std::size_t i = 0; i < arr->size(); ++i) {
            const toml::node& dn = *arr->get(i);
            std::string key = "device[" + std::to_string(i) + "]";
            const toml::table* dt = dn.as_table();
            if (!dt) fail(source, dn, key, "expected a table");
            check_keys(source, *dt, key + ".",
                       {"uri", "name", "estimator", "declination", "mount", "mag_mount"});
            DeviceConfig d;
            const toml::node* u = dt->get("uri");
            if (!u) fail(source, dn, key, "missing 'uri'");
            d.uri = get_string(source, *u, key + ".uri");
            if (auto* nm = dt->get("name")) d.name = get_string(source, *nm, key + ".name");
            if (auto* e = dt->get("estimator"))
                d.estimator = parse_estimator(source, *e, key + ".estimator");
            if (auto* dc = dt->get("declination"))
                d.declination_deg = get_number(source, *dc, key + ".declination", -180, 180);
            if (auto* m = dt->get("mount")) d.mount = parse_mount_value(source, *m, key + ".mount");
            if (auto* m = dt->get("mag_mount"))
                d.mag_mount = parse_mount_value(source, *m, key + ".mag_mount");
            c.devices.push_back(std::move(d));
        }
    }
    return c;
}

namespace {

// Configs are a few kB; this bounds what a wrong path (a log, a device) makes us read.
constexpr std::size_t kMaxConfigBytes = 1 << 20;

// The file's text; O_NONBLOCK so a FIFO cannot hang the start or a reload, and anything but a
// regular file is refused (a directory used to read as an empty configuration).
std::optional<std::string> read_config_file(const std::string& path, bool required) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        if (errno == ENOENT && !required) return std::nullopt;
        throw ConfigError(path + ": cannot open: " + std::strerror(errno));
    }
    struct stat st {};
    const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
    if (!regular || static_cast<std::size_t>(st.st_size) > kMaxConfigBytes) {
        ::close(fd);
        throw ConfigError(path + (S_ISDIR(st.st_mode) ? ": is a directory, not a config file"
                                  : regular           ? ": larger than 1 MiB, not a config file"
                                                      : ": not a regular file"));
    }
    std::string text;
    char buf[8192];
    ssize_t n;
    while ((n = ::read(fd, buf, sizeof buf)) != 0) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            throw ConfigError(path + ": cannot read: " + std::strerror(e));
        }
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > kMaxConfigBytes) break;  // grew while we read: parse what we have
    }
    ::close(fd);
    return text;
}

}  // namespace

Config load_config(const std::string& path, bool required) {
    const auto text = read_config_file(path, required);
    return text ? parse_config(*text, path) : Config{};
}

std::string default_state_dir() {
    if (geteuid() == 0) return "/var/lib/imud";
    if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x) return std::string(x) + "/imud";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.local/state/imud";
    return "/tmp/imud-state-" + std::to_string(getuid());
}

}  // namespace imud
