// Pacing: sample k is due at start + model time(k). The thread sleeps with an absolute
// deadline (no drift accumulates), at least batch_ms between wake-ups, and emits every due
// sample on waking in one SampleQueue::push_many.
#include "devices/sim/sim_device.hpp"

#include <algorithm>
#include <cerrno>
#include <ctime>

#include "devices/mono_clock.hpp"
#include "devices/uri.hpp"

namespace imud {
namespace {

const std::vector<std::string> kProfiles{"still", "turns",  "mixed", "motion",
                                         "faces", "tumble", "poses"};

}  // namespace

SimDevice::SimDevice(const SimConfig& config, std::string uri)
    : model_(config),
      initial_(config),
      batch_ns_(static_cast<std::int64_t>(config.batch_ms * 1e6)) {
    info_.uri = std::move(uri);
    info_.driver = "sim";
    info_.stable_id = "sim-" + std::to_string(config.seed);
    info_.model = "simulated 9-axis MEMS IMU";
    info_.has_mag = config.has_mag;
    info_.rate_hz = config.rate_hz;
}

SimDevice::~SimDevice() { stop(); }

void SimDevice::start(const DeviceContext& ctx) {
    if (thread_.joinable()) throw DeviceError("sim: already started");
    if (!ctx.queue) throw DeviceError("sim: no sample queue given");
    ctx_ = ctx;
    stop_ = false;
    {
        std::lock_guard lock(mu_);
        // A restart after stop() continues the stream where it was, time shifted to now.
        start_ns_ = mono_ns() - model_.next_t_ns();
    }
    thread_ = std::thread([this] { run(); });
}

void SimDevice::stop() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
}

void SimDevice::set_state(DeviceState s, std::string message) {
    status_.set(ctx_, s, std::move(message));
}

void SimDevice::run() {
    set_state(DeviceState::running);
    std::int64_t last_wake = mono_ns();
    while (!stop_) {
        const std::int64_t now = mono_ns();
        std::int64_t next_due = 0;
        due_.clear();
        {
            std::lock_guard lock(mu_);
            while (start_ns_ + model_.next_t_ns() <= now) {
                Sample s = model_.next();
                s.device = ctx_.slot;
                s.t_ns += start_ns_;
                due_.push_back(s);
            }
            next_due = start_ns_ + model_.next_t_ns();
        }
        ctx_.queue->push_many(due_.data(), due_.size());
        samples_.fetch_add(due_.size(), std::memory_order_relaxed);
        const std::int64_t wake =
            std::min(std::max(next_due, last_wake + batch_ns_), now + kMaxSleepNs);
        sleep_until_ns(wake);
        last_wake = wake;
        wakeups_.fetch_add(1, std::memory_order_relaxed);
    }
    set_state(DeviceState::stopped);
}

DeviceStatus SimDevice::status() const { return status_.get(); }

std::map<std::string, std::uint64_t> SimDevice::stats() const {
    return {{"samples", samples_.load()}, {"wakeups", wakeups_.load()}};
}

std::vector<ControlInfo> SimDevice::controls() const {
    ControlInfo rate;
    rate.name = "sampling_frequency";
    rate.type = ControlInfo::Type::real;
    rate.min = 1;
    rate.max = 8000;
    rate.unit = "Hz";
    rate.def = initial_.rate_hz;
    rate.doc = "output rate of gyroscope and accelerometer";
    ControlInfo profile;
    profile.name = "profile";
    profile.type = ControlInfo::Type::menu;
    profile.menu = kProfiles;
    profile.def = initial_.profile;
    profile.doc =
        "simulated motion: still, turns (slow about the vertical), mixed, motion, faces (six faces "
        "up in turn), tumble (every direction), poses (the faces, then cube corners)";
    ControlInfo dist;
    dist.name = "mag_disturbance";
    dist.type = ControlInfo::Type::boolean;
    dist.def = initial_.mag_disturbance;
    dist.doc = "a magnet approaches the sensor now and then";
    return {rate, profile, dist};
}

ControlValue SimDevice::get_control(const std::string& name) const {
    const ControlInfo c = find_control(controls(), name);
    std::lock_guard lock(mu_);
    if (c.name == "sampling_frequency") return model_.config().rate_hz;
    if (c.name == "profile") return model_.config().profile;
    return model_.config().mag_disturbance;
}

void SimDevice::set_control(const std::string& name, const ControlValue& value) {
    const ControlInfo c = find_control(controls(), name);
    const ControlValue v = check_control_value(c, value);
    std::lock_guard lock(mu_);
    if (c.name == "sampling_frequency") {
        model_.set_rate(std::get<double>(v));
        info_.rate_hz = std::get<double>(v);
    } else if (c.name == "profile") {
        model_.set_profile(std::get<std::string>(v));
    } else {
        model_.set_mag_disturbance(std::get<bool>(v));
    }
}

std::unique_ptr<Device> make_sim_device(const DeviceUri& uri) {
    return std::make_unique<SimDevice>(SimConfig::from_uri(uri), uri.text);
}

}  // namespace imud
