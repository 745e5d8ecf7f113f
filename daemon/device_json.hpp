// What clients see of a device, and its DEVICE / DEVICES / CONTROLS JSON objects.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "devices/control.hpp"
#include "devices/device.hpp"
#include "devices/mount.hpp"

namespace imud {

/// What a client sees of a device (DEVICES, DEVICE events).
struct DeviceView {
    std::uint32_t slot = 0;
    std::string name;
    DeviceInfo info;
    DeviceStatus status;
    std::string method;
    std::uint64_t samples = 0;
    std::uint64_t dropped = 0;    ///< lost to a full common queue
    std::uint64_t rejected = 0;   ///< refused by the estimator (NaN, saturation)
    double measured_rate_hz = 0;  ///< from the sample times, 0 until two samples arrived
    std::map<std::string, std::uint64_t> stats;
    bool restored = false;  ///< estimator state came from the state directory
    std::string warning;    ///< a lasting problem (a bad state file), "" when none
    Mount mount;            ///< sensor → body; shown as "mount"/"mag_mount" unless identity
    std::string capture;    ///< capture state (daemon/capture.hpp), "" = not captured
    std::uint64_t capture_dropped = 0;  ///< capture records lost (storage stalled or failing)
};

/// One DEVICE object; `event` is "add", "remove", "state" or nullptr (inside DEVICES).
nlohmann::json device_json(const DeviceView& v, const char* event);
/// JSON lines, each ending in '\n'.
std::string device_event_line(const DeviceView& v, const char* event);
/// DEVICES; `outputs` (an array: Outputs::to_json) is added as "outputs" when given.
std::string devices_line(const std::vector<DeviceView>& all,
                         const nlohmann::json& outputs = nlohmann::json());

nlohmann::json control_value_json(const ControlValue& v);
nlohmann::json control_json(const ControlInfo& c, const ControlValue& value);
/// The inverse of control_value_json, checked against the control's type.
/// Throws std::invalid_argument naming the control.
ControlValue control_value_from_json(const ControlInfo& c, const nlohmann::json& j);

}  // namespace imud
