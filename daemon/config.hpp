// imud's configuration: /etc/imud/imud.conf (TOML) merged with the command line.
#pragma once

#include <cmath>
#include <cstddef>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "daemon/capture_config.hpp"
#include "daemon/gpsd_config.hpp"
#include "daemon/mqtt_config.hpp"
#include "daemon/nmea_config.hpp"
#include "daemon/position_config.hpp"
#include "devices/mount.hpp"
#include "devices/usb/usb_scan.hpp"

namespace imud {

/// A config that cannot be used; what() is "FILE:LINE:COL: key 'x': reason".
class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct DeviceConfig {
    std::string uri;
    std::string name;  ///< "" = derived from the URI
    std::map<std::string, std::string>
        estimator;                 ///< parameter overrides, by est::param_table() name
    double declination_deg = NAN;  ///< set by hand (east positive); NaN = from [position]

    std::optional<Mat3> mount;      ///< sensor → body (else the URI's mount=, else identity)
    std::optional<Mat3> mag_mount;  ///< the magnetometer's, when its axes differ (else mount)

    /// A device given by its URI alone (--device, hotplug), the rest at their defaults.
    static DeviceConfig of_uri(std::string uri, std::string name = "") {
        DeviceConfig d;
        d.uri = std::move(uri);
        d.name = std::move(name);
        return d;
    }
};

/// The [usb] table: which USB devices are IMUs beyond the built-in ones, and whether imud
/// opens them itself when they are plugged in (libusb hotplug) instead of waiting for udev.
struct UsbConfig {
    std::vector<usb::UsbId> ids;  ///< extra VID:PIDs
    bool hotplug = false;
    bool operator==(const UsbConfig&) const = default;
};

struct Config {
    std::string socket_path;              ///< "" = the default (ipc/paths.hpp)
    std::string state_dir;                ///< "" = /var/lib/imud as root, else $XDG_STATE_HOME/imud
    std::string group;                    ///< socket group and privileged group; "" = none
    std::string user = "imud";            ///< drop to this user when started as root; "" = stay
    double save_interval_s = 5;           ///< how often estimator state is saved [s]
    std::size_t queue_capacity = 16384;   ///< samples in the common queue
    std::size_t client_buffer_kib = 256;  ///< per-client output buffer
    std::size_t max_clients = 1024;       ///< connections at once; more are told ERROR
    std::size_t max_clients_per_uid = 64;  ///< per user, below max_clients (0: no own cap)
    double first_request_timeout_s = 30;   ///< a client must ask something by then (0: never)
    std::map<std::string, std::string> estimator;  ///< defaults for every device
    std::vector<DeviceConfig> devices;
    UsbConfig usb;
    NmeaConfig nmea;          ///< [nmea]: NMEA 0183 over UDP and TCP
    MqttConfig mqtt;          ///< [mqtt]: publishing to a broker
    GpsdConfig gpsd;          ///< [gpsd]: the gpsd-compatible listener
    PositionConfig position;  ///< [position]: for the declination (true headings)
    CaptureConfig capture;    ///< [capture]: the flight recorder (--capture DIR)
};

/// Parses TOML text; `source` names the file in errors. Unknown keys are errors (typos).
Config parse_config(const std::string& text, const std::string& source);
/// Reads and parses a file; a missing file is an error only if `required`.
Config load_config(const std::string& path, bool required);

/// Default paths, depending on whether we run as root.
std::string default_state_dir();
inline constexpr const char* kDefaultConfigPath = "/etc/imud/imud.conf";

}  // namespace imud
