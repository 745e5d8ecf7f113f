#include "daemon/mount_config.hpp"

#include "daemon/config_values.hpp"
#include "devices/common_keys.hpp"

namespace imud {
namespace {

using namespace config_values;

Mat3 mount_rows(const std::string& source, const toml::array& rows, const std::string& key) {
    if (rows.size() != 3)
        fail(source, rows, key,
             "expected 3 rows of 3 numbers, [[r11,r12,r13],[r21,r22,r23],[r31,r32,r33]], got " +
                 std::to_string(rows.size()) + " rows");
    Mat3 m{};
    for (std::size_t i = 0; i < 3; ++i) {
        const toml::array* row = rows.get(i)->as_array();
        if (!row || row->size() != 3)
            fail(source, *rows.get(i), key,
                 "row " + std::to_string(i + 1) + ": expected 3 numbers");
        for (std::size_t j = 0; j < 3; ++j) {
            const toml::node& e = *row->get(j);
            auto v = e.value<double>();  // integers too: [[0,-1,0],...]
            if (!v || !e.is_number())
                fail(source, e, key, "row " + std::to_string(i + 1) + ": expected a number");
            m[i][j] = *v;
        }
    }
    return m;
}

}  // namespace

Mat3 parse_mount_value(const std::string& source, const toml::node& n, const std::string& key) {
    try {
        if (const toml::array* rows = n.as_array())
            return checked_rotation(mount_rows(source, *rows, key));
        if (auto s = n.value_exact<std::string>()) return parse_mount(*s);
    } catch (const MountError& e) {
        fail(source, n, key, e.what());
    }
    fail(source, n, key,
         "expected [[r11,r12,r13],[r21,r22,r23],[r31,r32,r33]] or a string (a preset such as "
         "\"rot-z-90\", or \"r11,...,r33\")");
}

Mount device_mount(const DeviceConfig& cfg) {
    const DeviceUri uri = DeviceUri::parse(cfg.uri);
    auto pick = [&](const std::optional<Mat3>& from_config, std::optional<Mat3> from_uri,
                    const char* key) {
        if (from_config && from_uri)
            throw MountError(std::string(key) + " is given both in the URI and in the config");
        return from_config ? from_config : from_uri;
    };
    return Mount::of(pick(cfg.mount, uri_mount(uri), "mount"),
                     pick(cfg.mag_mount, uri_mag_mount(uri), "mag_mount"));
}

void check_device_mounts(const Config& cfg) {
    for (const DeviceConfig& d : cfg.devices) {
        try {
            DeviceUri::parse(d.uri);
        } catch (const UriError&) {
            continue;  // not about the mount: reported when the device fails to open
        }
        try {
            device_mount(d);
        } catch (const std::exception& e) {
            const std::string who = d.name.empty() ? d.uri : d.name + " (" + d.uri + ")";
            throw ConfigError("device " + who + ": " + e.what());
        }
    }
}

}  // namespace imud
