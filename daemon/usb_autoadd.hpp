// imud's own USB hotplug ([usb] hotplug = true): libusb reports a USB device arriving, this
// waits until the kernel has bound its drivers and its nodes have settled (hidraw, or the IIO
// devices of hid-sensor-hub), opens the IMU with the URI that reads it, and closes it again when
// it leaves. The other path, udev + imud-device@.service + `imuctl hotplug`, needs no libusb.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "devices/usb/usb_scan.hpp"

namespace imud::usb {
class UsbHotplug;
struct UsbEvent;
}  // namespace imud::usb

namespace imud {

/// The URI imud opens by itself for a candidate (hid: or iio:), or "" and why not. Serial
/// devices are never opened this way: their protocol is not in the USB descriptors (udev rules
/// name it). Pure.
struct AutoOpen {
    std::string uri;
    std::string why_not;
};
AutoOpen hotplug_uri(const usb::UsbCandidate& c);

/// `uri` and an open device's URI name the same USB device: equal without the query, or the
/// open one is hid:VID:PID without a serial (hidapi opens the first such device). Pure.
bool same_usb_device(const std::string& uri, const std::string& open_uri);

class UsbAutoAdd {
public:
    struct Actions {
        /// Opens a device; returns its name. Throws on failure (retried until the deadline).
        std::function<std::string(const std::string& uri)> add;
        std::function<void(const std::string& name)> remove;
        /// A device reading this USB device is open already (configured, or added by udev).
        std::function<bool(const std::string& uri)> is_open;
    };
    struct Timing {
        std::chrono::milliseconds poll{100};    ///< how often sysfs is looked at
        std::chrono::milliseconds settle{400};  ///< nodes unchanged this long before opening
        std::chrono::milliseconds give_up{15000};
    };

    UsbAutoAdd(std::vector<usb::UsbId> configured, Actions actions,
               std::string sysfs_root = "/sys");
    UsbAutoAdd(std::vector<usb::UsbId> configured, Actions actions, std::string sysfs_root,
               Timing timing);
    /// Stops the watcher and the worker; devices it opened stay open (the daemon closes them).
    ~UsbAutoAdd();
    UsbAutoAdd(const UsbAutoAdd&) = delete;
    UsbAutoAdd& operator=(const UsbAutoAdd&) = delete;

    /// Starts libusb's hotplug watcher feeding post(), devices already attached first. Throws
    /// std::runtime_error when libusb has no hotplug support here.
    void watch();
    /// Hands one arrive/leave event to the worker; never blocks (libusb's thread calls it).
    void post(const usb::UsbEvent& e);

    /// Devices this opened and that are still attached: USB sysfs name -> device name.
    std::map<std::string, std::string> opened() const;

private:
    struct Pending;
    void run();
    void settle(Pending& p, std::chrono::steady_clock::time_point now, bool& done);

    std::vector<usb::UsbId> configured_;
    Actions actions_;
    std::string sysfs_root_;
    Timing timing_;

    mutable std::mutex mu_;
    std::condition_variable cv_;
    std::deque<usb::UsbEvent> events_;
    std::map<std::string, std::string> opened_;
    bool stop_ = false;

    std::map<std::string, std::unique_ptr<Pending>> pending_;  // worker thread only
    std::thread worker_;
    std::unique_ptr<usb::UsbHotplug> watcher_;  // destroyed first: no post() after that
};

}  // namespace imud
