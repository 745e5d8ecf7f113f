// imuctl devices: what the daemon has open; with --scan, the USB IMUs attached (no daemon), or
// with --scan --i2c the chips answering on an I2C bus; with --known, the VID:PIDs imud
// recognises by itself.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>

#include <toml++/toml.h>

#include "devices/bus/i2c_bus.hpp"
#include "devices/chips/chip_scan.hpp"
#include "devices/format_number.hpp"
#include "devices/usb/usb_scan.hpp"
#include "tools/imuctl/online.hpp"

namespace imuctl {

namespace {

struct ScanOptions {
    bool scan = false, known = false;
    std::vector<std::string> ids;                // --usb-ids
    std::string i2c;                             // --i2c: scan this bus instead of USB
    std::string config = "/etc/imud/imud.conf";  // its [usb] ids count as configured
    bool config_given = false;
};

// The [usb] ids of imud.conf (imud.conf(5)); a file that is not there adds none. imuctl reads
// only this key: the daemon checks the whole file.
std::vector<imud::usb::UsbId> config_ids(const ScanOptions& o) {
    if (o.config.empty()) return {};
    if (!std::ifstream(o.config)) {
        if (o.config_given) throw Failure(kInputError, o.config + ": cannot open");
        return {};
    }
    toml::table t;
    try {
        t = toml::parse_file(o.config);
    } catch (const toml::parse_error& e) {
        throw Failure(kInputError, o.config + ":" + std::to_string(e.source().begin.line) + ": " +
                                       std::string(e.description()));
    }
    std::vector<imud::usb::UsbId> out;
    auto add = [&](const std::string& text) {
        try {
            for (const auto& id : imud::usb::parse_usb_ids(text)) out.push_back(id);
        } catch (const std::invalid_argument& e) {
            throw Failure(kInputError, o.config + ": [usb] ids: " + e.what());
        }
    };
    const auto ids = t["usb"]["ids"];
    if (const auto* a = ids.as_array()) {
        for (const auto& e : *a)
            if (auto v = e.value<std::string>()) add(*v);
    } else if (auto v = ids.value<std::string>()) {
        add(*v);
    }
    return out;
}

void known(const GlobalOptions& g) {
    const auto table = imud::usb::known_usb_devices();
    if (g.json) {
        auto out = nlohmann::json::array();
        for (const auto& k : table)
            out.push_back(
                {{"usb", imud::usb::usb_id_string(k.id)}, {"what", k.what}, {"scheme", k.scheme}});
        std::cout << nlohmann::json{{"class", "KNOWN"}, {"devices", out}}.dump() << "\n";
        return;
    }
    std::vector<std::vector<std::string>> rows{{"USB", "SCHEME", "WHAT"}};
    for (const auto& k : table) rows.push_back({imud::usb::usb_id_string(k.id), k.scheme, k.what});
    print_table(rows);
    std::cout
        << "and any USB HID Sensors hub (usage page 0x20 with an accelerometer or gyrometer)\n";
}

// Known VID:PIDs and HID Sensors hubs, each with its serial number, nodes and a URI to add.
// The chips whose identity registers answer at their usual addresses (reads only).
void scan_i2c_bus(const GlobalOptions& g, const std::string& path) {
    // The bus itself must open; only its addresses may be absent.
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) throw Failure(kInputError, path + ": " + std::strerror(errno));
    ::close(fd);
    const auto hits = imud::chips::scan_i2c(
        [&](std::uint8_t a) { return std::make_unique<imud::bus::I2cBus>(path, a); });
    auto uri = [&](const imud::chips::ScanHit& h) {
        if (h.mag) return "mag=" + h.row;
        return "i2c:" + path + "?chip=" + h.row + "&addr=" + imud::format_hex_byte(h.address);
    };
    if (g.json) {
        auto out = nlohmann::json::array();
        for (const auto& h : hits)
            out.push_back(
                {{"address", h.address}, {"chip", h.row}, {"mag", h.mag}, {"uri", uri(h)}});
        std::cout << nlohmann::json{{"class", "SCAN"}, {"bus", path}, {"i2c", out}}.dump() << "\n";
        return;
    }
    std::vector<std::vector<std::string>> rows{{"ADDR", "CHIP", "KIND", "URI"}};
    for (const auto& h : hits)
        rows.push_back(
            {imud::format_hex_byte(h.address), h.row, h.mag ? "magnetometer" : "imu", uri(h)});
    print_table(rows);
}

void scan(const GlobalOptions& g, const ScanOptions& o) {
    if (!o.i2c.empty()) {
        scan_i2c_bus(g, o.i2c);
        return;
    }
    std::vector<imud::usb::UsbId> configured = config_ids(o);
    for (const auto& text : o.ids) {
        try {
            for (const auto& id : imud::usb::parse_usb_ids(text)) configured.push_back(id);
        } catch (const std::invalid_argument& e) {
            throw Failure(kUsage, std::string("--usb-ids: ") + e.what());
        }
    }
    const auto found = imud::usb::scan_usb(configured);
    if (g.json) {
        auto out = nlohmann::json::array();
        for (const auto& c : found) {
            auto nodes = nlohmann::json::array();
            for (const auto& n : c.nodes) {
                nlohmann::json j{
                    {"kind", n.kind}, {"path", n.path}, {"hid_sensors", n.hid_sensors}};
                if (!n.iio.empty()) j["iio"] = n.iio;
                nodes.push_back(j);
            }
            out.push_back({{"usb", imud::usb::usb_id_string(c.id)},
                           {"port", c.sysfs_name},
                           {"serial", c.serial},
                           {"product", c.product},
                           {"reason", c.reason},
                           {"nodes", nodes},
                           {"uri", c.uri}});
        }
        std::cout << nlohmann::json{{"class", "SCAN"}, {"candidates", out}}.dump() << "\n";
        return;
    }
    std::vector<std::vector<std::string>> rows{
        {"USB", "PORT", "SERIAL", "PRODUCT", "NODES", "WHY", "URI"}};
    for (const auto& c : found) {
        std::string nodes;
        for (const auto& n : c.nodes)
            nodes += (nodes.empty() ? "" : ",") + n.path + (n.iio.empty() ? "" : "(iio)");
        rows.push_back({imud::usb::usb_id_string(c.id), c.sysfs_name,
                        c.serial.empty() ? "-" : c.serial, c.product.empty() ? "-" : c.product,
                        nodes.empty() ? "-" : nodes, c.reason, c.uri.empty() ? "-" : c.uri});
    }
    print_table(rows);
    for (const auto& c : found)
        for (const auto& n : c.nodes)
            if (!n.iio.empty())
                std::cout << n.path << ": served by the kernel as " << n.iio << "; use " << c.uri
                          << "\n";
}

}  // namespace

void register_devices(CLI::App& app, GlobalOptions& g) {
    auto* cmd =
        app.add_subcommand("devices", "list the daemon's devices with their state and counters");
    auto o = std::make_shared<ScanOptions>();
    cmd->add_flag("--scan", o->scan,
                  "list attached USB IMUs (known and configured VID:PIDs, HID Sensors hubs) "
                  "without the daemon");
    cmd->add_option(
        "--usb-ids", o->ids,
        "with --scan: more VID:PIDs to list, e.g. 1209:0001 (besides imud.conf's [usb] ids)");
    cmd->add_option("--config", o->config,
                    "with --scan: imud.conf whose [usb] ids are listed too (\"\": none)")
        ->default_str(o->config)
        ->each([o](const std::string&) { o->config_given = true; });
    cmd->add_option("--i2c", o->i2c,
                    "with --scan: read the identity registers on this I2C bus (/dev/i2c-N) "
                    "instead of scanning USB");
    cmd->add_flag("--known", o->known, "list the USB VID:PIDs imud recognises by itself");
    cmd->callback([&g, o] {
        if (o->known) {
            known(g);
            return;
        }
        if (o->scan) {
            scan(g, *o);
            return;
        }
        auto c = connect(g);
        auto reply = ask(*c, "?DEVICES;", "DEVICES");
        if (g.json) {
            std::cout << reply.dump() << "\n";
            return;
        }
        std::vector<std::vector<std::string>> rows{
            {"PATH", "DRIVER", "STATE", "RATE/Hz", "MAG", "METHOD", "SAMPLES", "DROPPED", "ID"}};
        // Nominal rate; "~N" measured from the sample times where the device has no nominal one.
        auto rate = [](const nlohmann::json& d) {
            const double measured = d.value("measured_rate", 0.0);
            if (d.value("rate", 0.0) > 0 || measured <= 0) return cell(d["rate"]);
            return "~" + cell(nlohmann::json(std::round(measured * 10) / 10));
        };
        for (const auto& d : reply["devices"])
            rows.push_back({cell(d["path"]), cell(d["driver"]), cell(d["state"]), rate(d),
                            d.value("has_mag", false) ? "yes" : "no", cell(d["method"]),
                            cell(d["samples"]), cell(d["dropped"]), cell(d["id"])});
        print_table(rows);
        for (const auto& d : reply["devices"])
            if (d.contains("message"))
                std::cout << d.value("path", "") << ": " << d.value("message", "") << "\n";
        for (const auto& d : reply["devices"])
            if (d.contains("warning"))
                std::cout << d.value("path", "") << ": warning: " << d.value("warning", "") << "\n";
    });
}

}  // namespace imuctl
