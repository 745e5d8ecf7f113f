// Defaults of the Device interface and the control checks every backend shares, so that
// "?SET" errors read the same whatever the device.
#include "devices/device.hpp"

#include <cmath>
#include <cstdio>

#include "devices/format_number.hpp"
#include "devices/text.hpp"

namespace imud {
namespace {

std::string known_names(const std::vector<ControlInfo>& controls) {
    if (controls.empty()) return "this device has no controls";
    return "known: " + join(controls, ", ", [](const ControlInfo& c) { return c.name; });
}

DeviceError bad_value(const ControlInfo& info, const ControlValue& v, const std::string& expected) {
    return DeviceError("control '" + info.name + "': expected " + expected + ", got " +
                       control_value_string(v));
}

void check_range(const ControlInfo& info, double x, const ControlValue& v) {
    if (!(x >= info.min && x <= info.max))
        throw DeviceError("control '" + info.name + "': " + control_value_string(v) +
                          " is out of range [" + format_number(info.min) + ", " +
                          format_number(info.max) + "]" +
                          (info.unit.empty() ? "" : " " + info.unit));
}

}  // namespace

const char* device_state_name(DeviceState s) {
    switch (s) {
        case DeviceState::opening: return "opening";
        case DeviceState::running: return "running";
        case DeviceState::silent: return "silent";
        case DeviceState::ended: return "ended";
        case DeviceState::vanished: return "vanished";
        case DeviceState::failed: return "failed";
        case DeviceState::stopped: return "stopped";
    }
    return "unknown";
}

std::string control_value_string(const ControlValue& value) {
    if (const auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
    if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
    if (const auto* d = std::get_if<double>(&value)) return format_number(*d);
    return "'" + std::get<std::string>(value) + "'";
}

ControlInfo find_control(const std::vector<ControlInfo>& controls, const std::string& name) {
    for (const auto& c : controls)
        if (c.name == name) return c;
    throw DeviceError("unknown control '" + name + "' (" + known_names(controls) + ")");
}

ControlValue check_control_value(const ControlInfo& info, const ControlValue& value) {
    if (info.read_only) throw DeviceError("control '" + info.name + "' is read-only");
    switch (info.type) {
        case ControlInfo::Type::boolean:
            if (const auto* b = std::get_if<bool>(&value)) return *b;
            // JSON clients and config files often write booleans as 0/1.
            if (const auto* i = std::get_if<std::int64_t>(&value); i && (*i == 0 || *i == 1))
                return *i == 1;
            throw bad_value(info, value, "a boolean");
        case ControlInfo::Type::integer: {
            std::int64_t x = 0;
            if (const auto* i = std::get_if<std::int64_t>(&value)) {
                x = *i;
            } else if (const auto* d = std::get_if<double>(&value);
                       d && std::isfinite(*d) && std::trunc(*d) == *d && std::fabs(*d) < 9e18) {
                x = static_cast<std::int64_t>(*d);
            } else {
                throw bad_value(info, value, "an integer");
            }
            check_range(info, static_cast<double>(x), value);
            return x;
        }
        case ControlInfo::Type::real: {
            double x = 0;
            if (const auto* d = std::get_if<double>(&value)) {
                x = *d;
            } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
                x = static_cast<double>(*i);
            } else {
                throw bad_value(info, value, "a number");
            }
            if (!std::isfinite(x)) throw bad_value(info, value, "a finite number");
            check_range(info, x, value);
            return x;
        }
        case ControlInfo::Type::menu: {
            const auto* s = std::get_if<std::string>(&value);
            if (s)
                for (const auto& m : info.menu)
                    if (m == *s) return *s;
            throw bad_value(info, value, "one of " + join(info.menu));
        }
        case ControlInfo::Type::string:
            if (const auto* s = std::get_if<std::string>(&value)) return *s;
            throw bad_value(info, value, "a string");
    }
    throw DeviceError("control '" + info.name + "': unknown type");
}

ControlValue Device::get_control(const std::string& name) const {
    const ControlInfo info = find_control(controls(), name);
    // The control is listed but the backend did not implement reading it.
    throw DeviceError("control '" + info.name + "' cannot be read on this device");
}

void Device::set_control(const std::string& name, const ControlValue& value) {
    const ControlInfo info = find_control(controls(), name);
    check_control_value(info, value);
    throw DeviceError("control '" + info.name + "' cannot be set on this device");
}

void Device::self_test(SelfTestDone) {
    throw DeviceError(info().uri +
                      ": this device has no chip self-test (only i2c:/spi: chips "
                      "with one: mpu6500, mpu9250, icm20948, icm42688, lsm6dsx, lsm9ds1)");
}

}  // namespace imud
