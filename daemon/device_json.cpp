#include "daemon/device_json.hpp"

#include <cmath>
#include <stdexcept>

#include "ipc/messages.hpp"

namespace imud {

nlohmann::json device_json(const DeviceView& v, const char* event) {
    nlohmann::json j = {{"class", "DEVICE"},      {"path", v.name},
                        {"uri", v.info.uri},      {"driver", v.info.driver},
                        {"id", v.info.stable_id}, {"state", device_state_name(v.status.state)},
                        {"rate", v.info.rate_hz}, {"has_mag", v.info.has_mag},
                        {"method", v.method},     {"samples", v.samples},
                        {"dropped", v.dropped},   {"rejected", v.rejected},
                        {"restored", v.restored}};
    j["measured_rate"] = std::round(v.measured_rate_hz * 100) / 100;
    if (!v.info.model.empty()) j["model"] = v.info.model;
    if (!v.status.message.empty()) j["message"] = v.status.message;
    if (!v.warning.empty()) j["warning"] = v.warning;
    if (!v.stats.empty()) j["stats"] = v.stats;
    if (!is_identity(v.mount.imu)) j["mount"] = v.mount.imu;
    if (v.mount.mag != v.mount.imu) j["mag_mount"] = v.mount.mag;
    if (!v.capture.empty())
        j.update({{"capture", v.capture}, {"capture_dropped", v.capture_dropped}});
    if (event) j["event"] = event;
    return j;
}

std::string device_event_line(const DeviceView& v, const char* event) {
    return ipc::json_line(device_json(v, event));  // replaces invalid UTF-8 in names
}

std::string devices_line(const std::vector<DeviceView>& all, const nlohmann::json& outputs) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& v : all) arr.push_back(device_json(v, nullptr));
    nlohmann::json j = {{"class", "DEVICES"}, {"devices", arr}};
    if (outputs.is_array()) j["outputs"] = outputs;
    return ipc::json_line(j);
}

nlohmann::json control_value_json(const ControlValue& v) {
    return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

nlohmann::json control_json(const ControlInfo& c, const ControlValue& value) {
    nlohmann::json j = {{"name", c.name},
                        {"type", control_type_name(c.type)},
                        {"value", control_value_json(value)},
                        {"default", control_value_json(c.def)},
                        {"unit", c.unit},
                        {"doc", c.doc}};
    if (c.type == ControlInfo::Type::integer || c.type == ControlInfo::Type::real) {
        j["min"] = c.min;
        j["max"] = c.max;
        if (c.step > 0) j["step"] = c.step;
    }
    if (!c.menu.empty()) j["menu"] = c.menu;
    if (c.read_only) j["read_only"] = true;
    return j;
}

ControlValue control_value_from_json(const ControlInfo& c, const nlohmann::json& j) {
    auto bad = [&](const char* want) {
        return std::invalid_argument("control '" + c.name + "' takes " + want + ", got " +
                                     j.dump());
    };
    switch (c.type) {
        case ControlInfo::Type::boolean:
            if (!j.is_boolean()) throw bad("true or false");
            return j.get<bool>();
        case ControlInfo::Type::integer: {
            if (!j.is_number()) throw bad("an integer");
            double d = j.get<double>();
            // Beyond ±2^63 the cast is undefined; the control's own range is checked later.
            if (d != std::floor(d) || std::fabs(d) >= 9.2e18) throw bad("an integer");
            return static_cast<std::int64_t>(d);
        }
        case ControlInfo::Type::real:
            if (!j.is_number()) throw bad("a number");
            return j.get<double>();
        case ControlInfo::Type::menu:
        case ControlInfo::Type::string:
            if (!j.is_string()) throw bad("a string");
            return j.get<std::string>();
    }
    throw bad("a value");
}

}  // namespace imud
