#include "daemon/daemon.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "daemon/capture_request.hpp"
#include "daemon/configured_outputs.hpp"
#include "daemon/device_json.hpp"
#include "daemon/device_manager.hpp"
#include "daemon/device_opener.hpp"
#include "daemon/gpsd_position.hpp"
#include "daemon/log.hpp"
#include "daemon/mount_config.hpp"
#include "daemon/outputs.hpp"
#include "daemon/privileges.hpp"
#include "daemon/request_handler.hpp"
#include "daemon/state_store.hpp"
#include "daemon/systemd.hpp"
#include "daemon/usb_autoadd.hpp"
#include "estimator/params.hpp"
#include "ipc/paths.hpp"
#include "ipc/server.hpp"
#include "ipc/tcp_listen.hpp"

namespace imud {
namespace {

using Clock = std::chrono::steady_clock;

std::map<std::string, std::string> parse_params(const std::vector<std::string>& params) {
    std::map<std::string, std::string> out;
    est::Params probe;
    for (const auto& p : params) {
        auto eq = p.find('=');
        if (eq == std::string::npos || eq == 0)
            throw ConfigError("--param " + p + ": expected NAME=VALUE");
        std::string name = p.substr(0, eq), value = p.substr(eq + 1);
        if (auto err = est::set_param(probe, name, value))
            throw ConfigError("--param " + p + ": " + *err);
        out[name] = value;
    }
    return out;
}

// Brings the manager from the devices of `before` to those of `after`: opens what is new,
// closes what the config dropped. Devices added at run time (imuctl add, hotplug) are left alone.
void apply_devices(DeviceManager& mgr, const Config& before, const Config& after) {
    std::set<std::string> wanted, had;
    for (const auto& d : after.devices) wanted.insert(d.uri);
    for (const auto& d : before.devices) had.insert(d.uri);
    for (const auto& v : mgr.list())
        if (had.count(v.info.uri) && !wanted.count(v.info.uri)) {
            log::info("removing " + v.name + " (no longer configured)");
            mgr.remove(v.name);
        }
    std::set<std::string> open;
    for (const auto& v : mgr.list()) open.insert(v.info.uri);
    for (const auto& d : after.devices) {
        if (open.count(d.uri)) continue;
        try {
            DeviceView v = mgr.add(d, after.estimator);
            log::info("opened " + v.name + " (" + v.info.uri + ")" +
                      (v.restored ? ", estimator state restored" : ""));
            if (!v.warning.empty()) log::warn(v.name + ": " + v.warning);
        } catch (const std::exception& e) {
            // A missing or broken device is reported; the daemon serves the others.
            log::error("device " + d.uri + ": " + e.what());
        }
    }
}

std::string status_text(DeviceManager& mgr, ipc::Server& srv) {
    auto devs = mgr.list();
    std::size_t running = 0;
    for (const auto& v : devs) running += v.status.state == DeviceState::running;
    return std::to_string(running) + "/" + std::to_string(devs.size()) + " devices running, " +
           std::to_string(srv.client_count()) + " clients";
}

// [usb] hotplug: imud opens the USB IMUs that are plugged in (and those attached at start).
std::unique_ptr<UsbAutoAdd> start_usb_hotplug(
    const UsbConfig& usb, DeviceManager& mgr,
    std::function<std::map<std::string, std::string>()> defaults) {
    if (!usb.hotplug) return nullptr;
    UsbAutoAdd::Actions act;
    act.add = [&mgr, defaults](const std::string& uri) {
        DeviceView v = mgr.add(DeviceConfig::of_uri(uri), defaults());
        if (!v.warning.empty()) log::warn(v.name + ": " + v.warning);
        return v.name;
    };
    act.remove = [&mgr](const std::string& name) { mgr.remove(name); };
    act.is_open = [&mgr](const std::string& uri) {
        for (const auto& v : mgr.list())
            if (same_usb_device(uri, v.info.uri)) return true;
        return false;
    };
    auto a = std::make_unique<UsbAutoAdd>(usb.ids, std::move(act));
    try {
        a->watch();
    } catch (const std::exception& e) {
        log::warn(std::string("[usb] hotplug: ") + e.what() +
                  "; USB IMUs are opened only by the config, udev or imuctl add");
        return nullptr;
    }
    log::info("watching USB for IMUs (libusb hotplug)");
    // Debian's libusb takes its hotplug events from systemd-udevd's monitor, not the kernel's.
    std::error_code ec;
    if (!std::filesystem::exists("/run/udev/control", ec))
        log::warn(
            "[usb] hotplug: systemd-udevd does not seem to run (no /run/udev/control); a "
            "libusb built with udev gets no hotplug events without it");
    return a;
}

}  // namespace

Config effective_config(const CommandLine& cl) {
    // --config "" runs on the command line alone (tests, demos).
    Config c = cl.config_path.empty() ? Config{} : load_config(cl.config_path, cl.config_given);
    if (!cl.socket_path.empty()) c.socket_path = cl.socket_path;
    if (!cl.state_dir.empty()) c.state_dir = cl.state_dir;
    if (cl.user_given) c.user = cl.user;
    if (!cl.devices.empty()) {
        c.devices.clear();
        for (const auto& u : cl.devices) c.devices.push_back(DeviceConfig::of_uri(u));
    }
    for (const auto& [k, v] : parse_params(cl.params)) c.estimator[k] = v;
    check_device_mounts(c);  // a non-rotation stops the start (and a reload) here
    for (const auto& a : cl.gpsd_listen) {
        try {
            ipc::parse_host_port(a);
        } catch (const std::invalid_argument& e) {
            throw ConfigError("--gpsd-listen '" + a + "': " + e.what());
        }
        c.gpsd.listen.push_back(a);
    }
    c.nmea.udp.insert(c.nmea.udp.end(), cl.nmea_udp.begin(), cl.nmea_udp.end());
    if (!cl.mqtt_url.empty()) c.mqtt.url = cl.mqtt_url;
    if (!cl.capture_dir.empty()) c.capture.dir = capture_dir_argument(cl.capture_dir);
    if (c.socket_path.empty()) c.socket_path = ipc::default_socket_path();
    if (c.state_dir.empty()) c.state_dir = default_state_dir();
    return c;
}

namespace {

// Signals are taken synchronously by the main loop; block them before any thread starts.
sigset_t block_signals() {
    sigset_t sigs;
    sigemptyset(&sigs);
    for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&sigs, s);
    pthread_sigmask(SIG_BLOCK, &sigs, nullptr);
    signal(SIGPIPE, SIG_IGN);
    return sigs;
}

// Without a usable state directory the daemon runs on; the estimators just start fresh.
std::unique_ptr<StateStore> open_state_store(const CommandLine& cl, const Config& cfg) {
    if (cl.no_state) return nullptr;
    try {
        return std::make_unique<StateStore>(cfg.state_dir);
    } catch (const std::exception& e) {
        log::warn("state directory " + cfg.state_dir + ": " + e.what() +
                  "; estimator state will not persist");
        return nullptr;
    }
}

ipc::ServerOptions server_options(const Config& cfg) {
    ipc::ServerOptions so;
    so.path = cfg.socket_path;
    so.client_buffer_bytes = cfg.client_buffer_kib * 1024;
    so.max_clients = cfg.max_clients;
    so.max_clients_per_uid = cfg.max_clients_per_uid;
    so.first_request_timeout_s = cfg.first_request_timeout_s;
    so.log = [](const std::string& m) { log::warn(m); };
    return so;
}

Clock::duration save_interval(const Config& cfg) {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(cfg.save_interval_s));
}

// [position]: a fixed place gives the declination now, gpsd gives it with its first fix. A
// date or height outside the World Magnetic Model's range leaves headings magnetic.
std::unique_ptr<GpsdPosition> start_position(const PositionConfig& p, Declination& dec) {
    if (!p.gpsd.empty()) return std::make_unique<GpsdPosition>(p.gpsd, dec);
    if (p.fixed()) {
        try {
            dec.set_position({p.lat_deg, p.lon_deg, p.height_m}, unix_time_now());
            log::info("position: " + dec.describe());
        } catch (const std::invalid_argument& e) {
            log::warn(std::string("position: no declination, headings stay magnetic: ") + e.what());
        }
    }
    return nullptr;
}

// The estimator thread: runs the queued samples through the devices' estimators and publishes
// to the socket's clients and to the other outputs.
std::thread start_estimator(SampleQueue& queue, DeviceManager& devices, ipc::Server& server,
                            Outputs& outputs, const std::atomic<bool>& running) {
    return std::thread([&queue, &devices, &server, &outputs, &running] {
        std::vector<Sample> batch;
        batch.reserve(queue.capacity());
        auto publish = [&](const ipc::SampleReport& r, double rate) {
            server.publish(r, rate);
            outputs.publish(r, rate);
        };
        while (running.load(std::memory_order_relaxed)) {
            batch.clear();
            // Samples, status news (wake_consumer) and close() wake it: the timeout is only a
            // backstop, so an idle daemon does not wake 10 times a second.
            queue.pop_all(batch, std::chrono::seconds(5));
            server.begin_batch();
            devices.run_batch(batch, publish);
            server.end_batch();
        }
    });
}

// What the main loop shares with the other threads: the running config (ADD reads its
// estimator defaults under `mu`) and when the next periodic save is due.
struct Running {
    Config cfg;
    std::mutex mu;
    Clock::duration save_every{};
    Clock::time_point next_save{};
};

// SIGHUP: a new config applies to the estimator defaults, the devices and the save interval;
// the socket and [usb] need a restart; a bad config leaves the running one as it is.
void reload(const CommandLine& cl, Running& run, DeviceManager& devices) {
    systemd::notify_reloading();
    try {
        Config fresh = effective_config(cl);
        if (fresh.socket_path != run.cfg.socket_path)
            log::warn("socket path changes need a restart; keeping " + run.cfg.socket_path);
        if (!(fresh.usb == run.cfg.usb))
            log::warn("[usb] changes need a restart; keeping the running USB settings");
        if (!(fresh.nmea == run.cfg.nmea))
            log::warn("[nmea] changes need a restart; keeping the running NMEA output");
        if (!(fresh.mqtt == run.cfg.mqtt))
            log::warn("[mqtt] changes need a restart; keeping the running MQTT output");
        if (!(fresh.gpsd == run.cfg.gpsd))
            log::warn("[gpsd] changes need a restart; keeping the running gpsd listener");
        if (!(fresh.position == run.cfg.position))
            log::warn("[position] changes need a restart; keeping the running position");
        if (!(fresh.capture == run.cfg.capture))
            log::warn("[capture] changes need a restart (or imuctl capture start)");
        Config before = run.cfg;
        {
            std::lock_guard lock(run.mu);
            run.cfg.estimator = fresh.estimator;
            run.cfg.devices = fresh.devices;
            run.cfg.save_interval_s = fresh.save_interval_s;
        }
        apply_devices(devices, before, run.cfg);
        run.save_every = save_interval(run.cfg);
        run.next_save = std::min(run.next_save, Clock::now() + run.save_every);
        log::info("configuration reloaded");
    } catch (const std::exception& e) {
        log::error("reload refused, keeping the running configuration: " + std::string(e.what()));
    }
}

// Until SIGTERM or SIGINT: reloads on SIGHUP, saves the estimator states periodically and
// feeds the systemd watchdog (at least every third of its period).
void main_loop(const CommandLine& cl, const sigset_t& sigs, Running& run, DeviceManager& devices,
               ipc::Server& server) {
    auto watchdog = systemd::watchdog_interval();
    auto tick = std::chrono::milliseconds(1000);
    if (watchdog)
        tick = std::min(tick, std::chrono::duration_cast<std::chrono::milliseconds>(*watchdog / 3));
    run.save_every = save_interval(run.cfg);
    run.next_save = Clock::now() + run.save_every;
    for (;;) {
        timespec ts{static_cast<time_t>(tick.count() / 1000),
                    static_cast<long>((tick.count() % 1000) * 1000000)};
        int sig = sigtimedwait(&sigs, nullptr, &ts);
        if (sig == SIGTERM || sig == SIGINT) return;
        if (sig == SIGHUP) {
            reload(cl, run, devices);
            systemd::notify_ready(status_text(devices, server));
        }
        if (Clock::now() >= run.next_save) {
            for (const auto& p : devices.save_all()) log::warn(p);
            run.next_save = Clock::now() + run.save_every;
            systemd::notify_status(status_text(devices, server));
        }
        if (watchdog) systemd::notify_watchdog();
    }
}

}  // namespace

int run_daemon(const CommandLine& cl) {
    const sigset_t sigs = block_signals();
    Running run;
    try {
        run.cfg = effective_config(cl);
    } catch (const std::exception& e) {
        log::error(e.what());
        return 1;
    }
    const Config& cfg = run.cfg;  // changed only by reload(), under run.mu
    std::unique_ptr<StateStore> store = open_state_store(cl, cfg);
    auto estimator_defaults = [&run] {
        std::lock_guard lock(run.mu);
        return run.cfg.estimator;
    };

    ipc::ServerOptions so = server_options(cfg);
    std::unique_ptr<ipc::Server> server;
    SampleQueue queue(cfg.queue_capacity);
    ipc::Server* srv_ptr = nullptr;
    Outputs outputs;
    Capture capture;  // before the devices: they record into it until they are gone
    DeviceManager devices(queue, store.get(), [&srv_ptr, &outputs](const std::string& line) {
        if (srv_ptr) srv_ptr->broadcast(line);
        outputs.device_event(line);
    });
    DeviceOpener opener;  // ?ADD opens here, off the server thread and the table lock
    RequestHandler handler(devices, opener, estimator_defaults, &outputs);
    devices.set_capture(&capture);
    handler.set_capture(&capture);
    try {
        if (!cfg.group.empty()) so.group = so.privileged_group = group_id(cfg.group);
        if (auto fd = systemd::activated_socket()) so.listen_fd = *fd;
        server = std::make_unique<ipc::Server>(so, handler);
        add_configured_outputs(cfg, devices, outputs);
    } catch (const std::exception& e) {
        log::error(e.what());
        return 1;
    }
    srv_ptr = server.get();

    Declination declination;
    devices.set_declination(&declination);
    std::unique_ptr<GpsdPosition> gpsd_position = start_position(cfg.position, declination);
    apply_devices(devices, Config{}, cfg);
    try {
        if (store) give_directory_to(cfg.user, store->dir());
        prepare_capture(capture, cfg.capture, cfg.user);
        drop_privileges(cfg.user);
        start_configured_capture(capture, cfg.capture);
        outputs.start_all();  // unprivileged: none needs root (ports above 1023)
        // The devices opened above were announced before the outputs ran.
        for (const auto& v : devices.list()) outputs.device_event(device_event_line(v, "add"));
    } catch (const std::exception& e) {
        log::error(e.what());
        devices.remove_all();
        return 1;
    }

    std::atomic<bool> running{true};
    std::thread estimator = start_estimator(queue, devices, *server, outputs, running);
    server->start();
    log::info("listening on " + cfg.socket_path +
              (so.listen_fd >= 0 ? " (socket activation)" : ""));
    auto usb_hotplug = start_usb_hotplug(cfg.usb, devices, estimator_defaults);
    systemd::notify_ready(status_text(devices, *server));

    main_loop(cl, sigs, run, devices, *server);

    systemd::notify_stopping();
    log::info("stopping");
    usb_hotplug.reset();  // no more opens from USB events
    gpsd_position.reset();
    opener.stop();               // nor from ?ADD (an open in progress completes first)
    handler.stop_calibration();  // ?CALIBRATE collections end with an ERROR
    devices.remove_all();        // stops the device threads and saves every estimator state
    running = false;
    queue.close();
    estimator.join();
    capture.stop();      // writes what the last batches queued
    outputs.stop_all();  // after the last publish
    server->stop();
    return 0;
}

}  // namespace imud
