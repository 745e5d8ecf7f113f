// imud: the IMU daemon. Parses the command line and hands over to run_daemon().
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "daemon/daemon.hpp"
#include "devices/registry.hpp"

namespace {

int parse_and_run(int argc, char** argv) {
    imud::CommandLine cl;
    std::string schemes;
    for (const auto& s : imud::device_schemes()) schemes += (schemes.empty() ? "" : ", ") + s;

    CLI::App app{"imud: IMU daemon with gyro bias compensation, serving clients over a Unix socket",
                 "imud"};
    app.set_version_flag("--version", std::string("imud ") + IMUD_VERSION);
    app.add_option("-c,--config", cl.config_path,
                   "configuration file (TOML); \"\" = none, the command line alone")
        ->default_str(imud::kDefaultConfigPath)
        ->each([&](const std::string&) { cl.config_given = true; });
    app.add_flag("-F,--foreground", cl.foreground,
                 "stay in the foreground (imud never forks; accepted for gpsd-like scripts)");
    app.add_option(
        "-s,--socket", cl.socket_path,
        "socket path (default: /run/imud/imud.sock as root, else $XDG_RUNTIME_DIR/imud/imud.sock)");
    app.add_option("--state-dir", cl.state_dir,
                   "where estimator state is saved (default: /var/lib/imud as root, else "
                   "$XDG_STATE_HOME/imud)");
    app.add_option(
        "-d,--device", cl.devices,
        "device URI, repeatable; replaces the config's devices (schemes: " + schemes + ")");
    app.add_option("-p,--param", cl.params,
                   "estimator parameter NAME=VALUE for every device, repeatable");
    app.add_option("-u,--user", cl.user,
                   "user to run as after opening devices when started as root (\"\" = stay root)")
        ->each([&](const std::string&) { cl.user_given = true; });
    app.add_flag("--no-state", cl.no_state, "neither restore nor save estimator state");
    app.add_option("--gpsd-listen", cl.gpsd_listen,
                   "serve gpsd's protocol (ATT objects) on ADDR:PORT, e.g. 127.0.0.1:2947 or "
                   "[::1]:2947; repeatable");
    app.add_option("--nmea-udp", cl.nmea_udp,
                   "send NMEA 0183 heading/attitude to HOST:PORT over UDP, repeatable");
    app.add_option(
        "--mqtt", cl.mqtt_url,
        "publish to an MQTT broker, mqtt://HOST[:PORT] or mqtts://..; replaces [mqtt] url");
    app.add_option("--capture", cl.capture_dir,
                   "record every raw sample to rotating CSV files in DIR (one folder per device; "
                   "[capture] in imud.conf for the limits)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    }
    return imud::run_daemon(cl);
}

}  // namespace

// run_daemon reports its own errors; this catches what escapes it (bad_alloc, a bug), so that
// the process still says why it stops and exits 1 instead of aborting.
int main(int argc, char** argv) {
    try {
        return parse_and_run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "imud: " << e.what() << std::endl;
    } catch (...) {
        std::cerr << "imud: unknown exception" << std::endl;
    }
    return 1;
}
