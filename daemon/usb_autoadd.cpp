#include "daemon/usb_autoadd.hpp"

#include <stdexcept>

#include "daemon/log.hpp"
#include "devices/usb/usb_hotplug.hpp"

namespace imud {
namespace {

using Clock = std::chrono::steady_clock;

std::string without_query(const std::string& uri) { return uri.substr(0, uri.find('?')); }

// What of the sysfs view decides the URI: when this stops changing, the drivers are bound.
std::string nodes_key(const usb::UsbCandidate& c) {
    std::string k;
    for (const auto& n : c.nodes)
        k += n.kind + "|" + n.path + "|" + (n.hid_sensors ? "s" : "") + "|" + n.iio + "|" +
             n.iio_parent + ";";
    return k;
}

std::string label(const usb::UsbEvent& e) {
    return "USB " + usb::usb_id_string(e.id) + " at " + e.sysfs_name +
           (e.serial.empty() ? "" : ", serial " + e.serial);
}

}  // namespace

AutoOpen hotplug_uri(const usb::UsbCandidate& c) {
    if (c.nodes.empty()) return {"", "no hidraw, tty or IIO node"};
    const std::string uri = usb::suggest_uri(c);
    if (uri.rfind("iio:", 0) == 0) return {uri, ""};
    if (uri.rfind("hid:", 0) == 0) {
        // A hidraw node that is neither HID Sensors nor a vendor profile is only a guess of
        // --scan's; opening it would fail on every report.
        for (const auto& n : c.nodes)
            if (n.kind == "hidraw" && n.hid_sensors) return {uri, ""};
        if (usb::match_usb(c.id, {}, usb::known_usb_devices())) return {uri, ""};
        return {"", "its HID reports are neither HID Sensors nor a known vendor layout"};
    }
    if (uri.rfind("serial:", 0) == 0)
        return {"",
                "a serial device: its protocol is not in the USB descriptors, so a udev "
                "rule names it (imud(8), HOTPLUG)"};
    return {"", "no node imud can read"};
}

bool same_usb_device(const std::string& uri, const std::string& open_uri) {
    const std::string a = without_query(uri), b = without_query(open_uri);
    if (a == b) return true;
    // hid:VID:PID (9 characters after "hid:") opens the first device of that VID:PID.
    return b.rfind("hid:", 0) == 0 && b.size() == 13 && a.rfind(b + ":", 0) == 0;
}

struct UsbAutoAdd::Pending {
    usb::UsbEvent event;
    Clock::time_point arrived, changed;
    std::string key = "\x01";  // never a real key: the first look counts as a change
    std::string last_error;
};

UsbAutoAdd::UsbAutoAdd(std::vector<usb::UsbId> configured, Actions actions, std::string sysfs_root)
    : UsbAutoAdd(std::move(configured), std::move(actions), std::move(sysfs_root), Timing{}) {}

UsbAutoAdd::UsbAutoAdd(std::vector<usb::UsbId> configured, Actions actions, std::string sysfs_root,
                       Timing timing)
    : configured_(std::move(configured)),
      actions_(std::move(actions)),
      sysfs_root_(std::move(sysfs_root)),
      timing_(timing) {
    worker_ = std::thread([this] { run(); });
}

UsbAutoAdd::~UsbAutoAdd() {
    watcher_.reset();
    {
        std::lock_guard lock(mu_);
        stop_ = true;
    }
    cv_.notify_all();
    worker_.join();
}

void UsbAutoAdd::watch() {
    watcher_ = std::make_unique<usb::UsbHotplug>(
        std::vector<usb::UsbId>{}, [this](const usb::UsbEvent& e) { post(e); },
        /*include_present=*/true, sysfs_root_);
}

void UsbAutoAdd::post(const usb::UsbEvent& e) {
    {
        std::lock_guard lock(mu_);
        events_.push_back(e);
    }
    cv_.notify_all();
}

std::map<std::string, std::string> UsbAutoAdd::opened() const {
    std::lock_guard lock(mu_);
    return opened_;
}

void UsbAutoAdd::run() {
    for (;;) {
        std::deque<usb::UsbEvent> events;
        {
            std::unique_lock lock(mu_);
            cv_.wait_for(lock, timing_.poll, [this] { return stop_ || !events_.empty(); });
            if (stop_) return;
            events.swap(events_);
        }
        const auto now = Clock::now();
        for (auto& e : events) {
            if (e.arrived) {
                auto p = std::make_unique<Pending>();
                p->event = e;
                p->arrived = p->changed = now;
                pending_[e.sysfs_name] = std::move(p);
                continue;
            }
            pending_.erase(e.sysfs_name);
            std::string name;
            {
                std::lock_guard lock(mu_);
                if (auto it = opened_.find(e.sysfs_name); it != opened_.end()) {
                    name = it->second;
                    opened_.erase(it);
                }
            }
            if (name.empty()) continue;  // not ours: its backend sees the vanish itself
            try {
                actions_.remove(name);
                log::info(label(e) + " left: closed " + name);
            } catch (const std::exception& err) {
                log::error(label(e) + " left: closing " + name + ": " + err.what());
            }
        }
        for (auto it = pending_.begin(); it != pending_.end();) {
            bool done = false;
            settle(*it->second, now, done);
            it = done ? pending_.erase(it) : std::next(it);
        }
    }
}

void UsbAutoAdd::settle(Pending& p, Clock::time_point now, bool& done) {
    const auto cand = usb::usb_candidate(p.event.id, p.event.sysfs_name, configured_, sysfs_root_);
    const bool late = now - p.arrived >= timing_.give_up;
    // A HID Sensors hub is only recognisable once its hidraw or IIO nodes exist, so a device
    // that is no candidate yet is looked at again until the deadline, quietly.
    if (!cand) {
        done = late;
        return;
    }
    if (p.event.serial.empty()) p.event.serial = cand->serial;
    const std::string key = nodes_key(*cand);
    if (key != p.key) {
        p.key = key;
        p.changed = now;
    }
    const bool settled = now - p.changed >= timing_.settle;
    const AutoOpen how = hotplug_uri(*cand);
    if (settled && how.uri.empty() && !cand->nodes.empty()) {
        log::info(label(p.event) + ", " + cand->reason + ": not opened: " + how.why_not);
        done = true;
        return;
    }
    if (!settled || how.uri.empty()) {
        if (late) {
            const std::string why = !p.last_error.empty()  ? "cannot open: " + p.last_error
                                    : !how.why_not.empty() ? how.why_not
                                                           : "its nodes kept changing";
            log::warn(label(p.event) + ", " + cand->reason + ": not opened within " +
                      std::to_string(timing_.give_up.count() / 1000) + " s of the plug: " + why);
            done = true;
        }
        return;
    }
    if (actions_.is_open(how.uri)) {
        done = true;  // configured, or udev's hotplug add got there first
        return;
    }
    try {
        const std::string name = actions_.add(how.uri);
        {
            std::lock_guard lock(mu_);
            opened_[p.event.sysfs_name] = name;
        }
        log::info(label(p.event) + ", " + cand->reason + ": opened " + name + " (" + how.uri + ")");
        done = true;
    } catch (const std::exception& err) {
        p.last_error = err.what();  // e.g. the node is not readable yet: try again
        if (late) {
            log::error(label(p.event) + ": cannot open " + how.uri + ": " + p.last_error);
            done = true;
        }
    }
}

}  // namespace imud
