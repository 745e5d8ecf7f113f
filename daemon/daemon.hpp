// The imud process: owns the queue, the devices, the estimator thread and the socket server,
// and runs the main loop (signals, periodic state saves, watchdog, config reload).
#pragma once

#include <string>
#include <vector>

#include "daemon/config.hpp"

namespace imud {

/// What the command line says; empty/unset fields fall back to the config file.
struct CommandLine {
    std::string config_path = kDefaultConfigPath;
    bool config_given = false;  ///< --config was given: the file must exist
    bool foreground = false;
    std::string socket_path;
    std::string state_dir;
    std::vector<std::string> devices;  ///< --device URI; replaces the config's devices
    std::vector<std::string> params;   ///< --param NAME=VALUE, estimator defaults
    bool no_state = false;             ///< --no-state: neither restore nor save
    std::string user;                  ///< --user; "" = the config's
    bool user_given = false;
    std::vector<std::string> gpsd_listen;  ///< --gpsd-listen ADDR:PORT, added to [gpsd] listen
    std::vector<std::string> nmea_udp;     ///< --nmea-udp HOST:PORT, added to [nmea] udp
    /// --mqtt URL, replaces [mqtt] url
    std::string mqtt_url;
    std::string capture_dir;  ///< --capture DIR: [capture] on (defaults), dir replaced
};

/// Merges config and command line into the effective configuration. Throws ConfigError.
Config effective_config(const CommandLine& cl);

/// Runs until SIGTERM/SIGINT. Returns the process exit code.
int run_daemon(const CommandLine& cl);

}  // namespace imud
