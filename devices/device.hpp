// The interface every backend implements (sim, replay, serial, i2c, spi, iio, hid).
// A device owns its reader thread: start() spawns it, stop() joins it. Samples go to the
// common SampleQueue tagged with the slot the manager gave it; status changes go to a callback.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "devices/control.hpp"
#include "devices/sample_queue.hpp"
#include "devices/self_test.hpp"

namespace imud {

/// Thrown by backends for anything the user must fix (missing node, wrong chip, bad option).
class DeviceError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class DeviceState {
    opening,   ///< created, not yet streaming
    running,   ///< delivering samples
    silent,    ///< open, but no valid frame for a while (wrong baud/protocol?)
    ended,     ///< a finite source (replay) reached its end
    vanished,  ///< the node went away (EIO, ENODEV, hangup); may come back
    failed,    ///< unrecoverable error, see DeviceStatus::message
    stopped,   ///< stop() was called
};
const char* device_state_name(DeviceState s);

struct DeviceStatus {
    DeviceState state = DeviceState::opening;
    std::string message;  ///< human-readable reason for the state, "" when none
};

struct DeviceInfo {
    std::string uri;        ///< as given by the user
    std::string driver;     ///< backend name: "sim", "replay", "serial", ...
    std::string path;       ///< node or file, "" for sim
    std::string stable_id;  ///< survives replug: USB serial where there is one, else path+protocol
    std::string model;      ///< chip or product name, "" when unknown
    bool has_mag = true;
    double rate_hz = 0;  ///< nominal output rate
};

struct DeviceContext {
    SampleQueue* queue = nullptr;
    std::uint32_t slot = 0;
    std::function<void(const DeviceStatus&)> on_status;  ///< called from the device thread
};

/// The control called `name` in `controls`; throws DeviceError listing the known names.
ControlInfo find_control(const std::vector<ControlInfo>& controls, const std::string& name);

/// Checks `value` against `info` (type, range, menu, read-only) and returns it in the control's
/// own type (an integer given for a real becomes a double, 0/1 for a boolean becomes a bool).
/// Throws DeviceError naming the control and what was expected. Backends call it in set_control.
ControlValue check_control_value(const ControlInfo& info, const ControlValue& value);

/// A control value as text, for messages and logs ("true", "1000", "mixed").
std::string control_value_string(const ControlValue& value);

class Device {
public:
    virtual ~Device() = default;
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    virtual const DeviceInfo& info() const = 0;
    /// Opens the node and starts the reader thread. Throws DeviceError.
    virtual void start(const DeviceContext& ctx) = 0;
    /// Stops and joins the reader thread; idempotent.
    virtual void stop() = 0;
    virtual DeviceStatus status() const = 0;
    /// Counters for ?DEVICES (samples, frames_ok, frames_bad, garbage_bytes, ...).
    virtual std::map<std::string, std::uint64_t> stats() const = 0;

    virtual std::vector<ControlInfo> controls() const { return {}; }
    /// Throws DeviceError for an unknown name or a value out of range.
    virtual ControlValue get_control(const std::string& name) const;
    virtual void set_control(const std::string& name, const ControlValue& value);

    /// Opaque device state the daemon saves with the estimator's, under "device" in the state
    /// file (BNO055: its calibration profile); "" = none. Any thread.
    virtual std::string saved_state() const { return {}; }
    /// The saved text of an earlier run, given before start(), which applies it.
    virtual void restore_state(const std::string& /*state*/) {}

    /// Runs the chip's own self-test (i2c:/spi: chips that have one) and calls `done` once with
    /// the result, from the device's own thread, then streams on. Returns at once; throws
    /// DeviceError when the device has no self-test (the default) or cannot run one now.
    using SelfTestDone = std::function<void(SelfTestResult)>;
    virtual void self_test(SelfTestDone done);

protected:
    Device() = default;
};

}  // namespace imud
