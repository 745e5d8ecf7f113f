#include "daemon/request_handler.hpp"

#include <time.h>

#include <stdexcept>

#include "daemon/capture_request.hpp"
#include "daemon/log.hpp"
#include "daemon/self_test_request.hpp"
#include "devices/uri.hpp"
#include "ipc/messages.hpp"

namespace imud {
namespace {

using nlohmann::json;

// Thrown inside a request to turn into one ERROR reply.
struct BadRequest : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string string_arg(const ipc::Request& r, const char* key, bool required) {
    auto it = r.args.find(key);
    if (it == r.args.end()) {
        if (required) throw BadRequest("?" + r.name + " needs \"" + key + "\"");
        return {};
    }
    if (!it->is_string()) throw BadRequest("?" + r.name + ": \"" + key + "\" must be a string");
    // "" would match every device without a node path ("sim0", then "sim1", ...).
    if (it->get_ref<const std::string&>().empty())
        throw BadRequest("?" + r.name + ": \"" + key + "\" is empty" +
                         (required ? "" : " (leave it out instead)"));
    return it->get<std::string>();
}

void only_keys(const ipc::Request& r, std::initializer_list<const char*> keys) {
    for (auto it = r.args.begin(); it != r.args.end(); ++it) {
        bool ok = false;
        for (const char* k : keys) ok = ok || it.key() == k;
        if (!ok) throw BadRequest("?" + r.name + ": unknown key \"" + it.key() + "\"");
    }
}

std::int64_t monotonic_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

json parsed(const std::string& line) { return json::parse(line); }

}  // namespace

RequestHandler::RequestHandler(
    DeviceManager& devices, DeviceOpener& opener,
    std::function<std::map<std::string, std::string>()> estimator_defaults, const Outputs* outputs)
    : devices_(devices),
      opener_(opener),
      estimator_defaults_(std::move(estimator_defaults)),
      outputs_(outputs) {}

std::optional<double> RequestHandler::device_rate(const std::string& device) {
    return devices_.rate(device);
}

std::string RequestHandler::devices_line() {
    if (!outputs_ || outputs_->empty()) return imud::devices_line(devices_.list());
    return imud::devices_line(devices_.list(), outputs_->to_json());
}

std::vector<std::string> RequestHandler::handle(const ipc::Request& r, const ipc::Peer&) {
    try {
        if (r.name == "DEVICES") return {devices_line()};
        if (r.name == "POLL") return poll(r);
        if (r.name == "BIAS") return bias(r);
        if (r.name == "GET") return get(r);
        if (r.name == "SET") return set(r);
        if (r.name == "RESET") return reset(r);
        if (r.name == "REMOVE") return remove(r);
        return {ipc::encode_error("?" + r.name + " is not handled by this daemon")};
    } catch (const std::exception& e) {
        return {ipc::encode_error(e.what())};
    }
}

// POLL: the latest estimate of every device (or one), gpsd's POLL shape.
std::vector<std::string> RequestHandler::poll(const ipc::Request& r) {
    only_keys(r, {"device"});
    std::string dev = string_arg(r, "device", false);
    if (!dev.empty() && !devices_.find(dev)) throw BadRequest("no device '" + dev + "'");
    json imu = json::array(), corrected = json::array(), att = json::array(), bias = json::array();
    auto latest = devices_.latest(dev);
    for (const auto& rep : latest) {
        imu.push_back(parsed(ipc::encode(rep, ipc::Stream::raw)));
        corrected.push_back(parsed(ipc::encode(rep, ipc::Stream::corrected)));
        // One ATT line, or two when the device has its own attitude (att_source "device").
        const std::string att_lines = ipc::encode(rep, ipc::Stream::attitude);
        for (std::size_t b = 0, e; (e = att_lines.find('\n', b)) != std::string::npos; b = e + 1)
            att.push_back(parsed(att_lines.substr(b, e - b + 1)));
        bias.push_back(parsed(ipc::encode(rep, ipc::Stream::bias)));
    }
    json j = {{"class", "POLL"}, {"t_ns", monotonic_ns()}, {"active", latest.size()},
              {"imu", imu},      {"corrected", corrected}, {"att", att},
              {"bias", bias}};
    return {ipc::json_line(j)};
}

std::vector<std::string> RequestHandler::bias(const ipc::Request& r) {
    only_keys(r, {"device"});
    std::string dev = string_arg(r, "device", false);
    if (!dev.empty() && !devices_.find(dev)) throw BadRequest("no device '" + dev + "'");
    std::vector<std::string> out;
    for (const auto& rep : devices_.latest(dev)) out.push_back(ipc::encode(rep, ipc::Stream::bias));
    if (out.empty())
        throw BadRequest("no bias estimate yet" + (dev.empty() ? "" : " for '" + dev + "'"));
    return out;
}

std::vector<std::string> RequestHandler::get(const ipc::Request& r) {
    only_keys(r, {"device", "name"});
    std::string dev = string_arg(r, "device", true);
    std::string name = string_arg(r, "name", false);
    json controls = json::array();
    for (const auto& [info, value] : devices_.controls(dev))
        if (name.empty() || info.name == name) controls.push_back(control_json(info, value));
    if (!name.empty() && controls.empty())
        throw BadRequest("device '" + dev + "' has no control '" + name + "'");
    return {ipc::json_line({{"class", "CONTROLS"}, {"device", dev}, {"controls", controls}})};
}

// SET={"device":D,"name":N,"value":V} or SET={"device":D,"controls":{N:V,...}}. Every value is
// checked before any is applied, so a bad one leaves the device as it was.
std::vector<std::string> RequestHandler::set(const ipc::Request& r) {
    only_keys(r, {"device", "name", "value", "controls"});
    std::string dev = string_arg(r, "device", true);
    json wanted = json::object();
    if (r.args.contains("controls")) {
        if (!r.args["controls"].is_object())
            throw BadRequest("?SET: \"controls\" must be an object");
        wanted = r.args["controls"];
    }
    if (r.args.contains("name")) {
        if (!r.args.contains("value")) throw BadRequest("?SET needs \"value\" with \"name\"");
        wanted[string_arg(r, "name", true)] = r.args["value"];
    }
    if (wanted.empty()) throw BadRequest("?SET needs \"name\" and \"value\", or \"controls\"");
    auto all = devices_.controls(dev);
    std::vector<std::pair<std::string, ControlValue>> changes;
    for (auto it = wanted.begin(); it != wanted.end(); ++it) {
        const ControlInfo* info = nullptr;
        for (const auto& c : all)
            if (c.first.name == it.key()) info = &c.first;
        if (!info) throw BadRequest("device '" + dev + "' has no control '" + it.key() + "'");
        if (info->read_only) throw BadRequest("control '" + it.key() + "' is read-only");
        changes.emplace_back(it.key(), control_value_from_json(*info, *it));
    }
    devices_.set_controls(dev, changes);
    json controls = json::array();
    for (const auto& [info, value] : devices_.controls(dev))
        if (wanted.contains(info.name)) controls.push_back(control_json(info, value));
    return {ipc::json_line({{"class", "CONTROLS"}, {"device", dev}, {"controls", controls}})};
}

// RESET={"device":D} forgets one device's learned state; plain ?RESET; every device's.
std::vector<std::string> RequestHandler::reset(const ipc::Request& r) {
    only_keys(r, {"device"});
    std::string dev = string_arg(r, "device", false);
    std::vector<std::string> names;
    if (dev.empty())
        for (const auto& v : devices_.list()) names.push_back(v.name);
    else
        names.push_back(dev);
    std::vector<std::string> out;
    for (const auto& n : names) {
        if (!devices_.reset_estimator(n)) throw BadRequest("no device '" + n + "'");
        out.push_back(ipc::json_line({{"class", "RESET"}, {"device", n}}));
    }
    if (out.empty()) throw BadRequest("no devices to reset");
    return out;
}

bool RequestHandler::handle_later(const ipc::Request& r, const ipc::Peer&, ipc::Reply reply) {
    if (r.name == "CAPTURE") return capture_later(capture_, opener_, r.args, reply);
    if (calibration_.handle_later(r, reply)) return true;
    if (r.name == "SELFTEST") return handle_self_test(devices_, r, reply);
    if (r.name != "ADD") return false;
    DeviceConfig cfg;
    try {
        cfg = add_config(r);
    } catch (const std::exception& e) {
        reply({ipc::encode_error(e.what())});
        return true;
    }
    auto job = [this, cfg, reply] {
        try {
            add(cfg, reply);
        } catch (const std::exception& e) {
            reply({ipc::encode_error(e.what())});
        }
    };
    if (!opener_.post(std::move(job)))
        reply(
            {ipc::encode_error("?ADD: imud is stopping, or too many opens are queued; try again")});
    return true;
}

DeviceConfig RequestHandler::add_config(const ipc::Request& r) {
    only_keys(r, {"uri", "name"});
    DeviceConfig cfg;
    cfg.uri = string_arg(r, "uri", true);
    cfg.name = string_arg(r, "name", false);
    refuse_if_open(cfg.uri);
    return cfg;
}

void RequestHandler::refuse_if_open(const std::string& uri) {
    for (const auto& v : devices_.list())
        if (v.info.uri == uri) throw BadRequest("device '" + v.name + "' is already open");
}

// On the opener's thread: the open may take long, the table lock is not held meanwhile. The
// reply is queued as the slot is published, so it precedes the device's first samples.
void RequestHandler::add(const DeviceConfig& cfg, const ipc::Reply& reply) {
    refuse_if_open(cfg.uri);  // again: an ?ADD of the same URI may have been queued before
    DeviceView v = devices_.add(cfg, estimator_defaults_(), [&reply](const DeviceView& added) {
        reply({device_event_line(added, "add")});
    });
    log::info("opened " + v.name + " (" + v.info.uri + ") on request" +
              (v.restored ? ", estimator state restored" : ""));
    if (!v.warning.empty()) log::warn(v.name + ": " + v.warning);
}

std::vector<std::string> RequestHandler::remove(const ipc::Request& r) {
    only_keys(r, {"device"});
    std::string dev = string_arg(r, "device", true);
    auto v = devices_.find(dev);
    if (!v || !devices_.remove(dev)) throw BadRequest("no device '" + dev + "'");
    v->status.state = DeviceState::stopped;
    return {device_event_line(*v, "remove")};
}

}  // namespace imud
