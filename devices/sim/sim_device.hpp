// The `sim:` device: a SimModel paced in real time on CLOCK_MONOTONIC by its own thread.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "devices/device.hpp"
#include "devices/sim/sim_model.hpp"
#include "devices/status_cell.hpp"

namespace imud {

class SimDevice final : public Device {
public:
    /// `uri` is kept for info() only.
    SimDevice(const SimConfig& config, std::string uri);
    ~SimDevice() override;

    const DeviceInfo& info() const override { return info_; }
    void start(const DeviceContext& ctx) override;
    void stop() override;
    DeviceStatus status() const override;
    std::map<std::string, std::uint64_t> stats() const override;

    /// sampling_frequency [Hz] 1..8000 (live), profile (menu), mag_disturbance (bool); their
    /// defaults are the values the URI gave. Setting sampling_frequency also updates
    /// info().rate_hz, so call info() and set_control() from the same (manager) thread.
    std::vector<ControlInfo> controls() const override;
    ControlValue get_control(const std::string& name) const override;
    void set_control(const std::string& name, const ControlValue& value) override;

    /// Longest sleep between wake-ups [ns]: bounds the reaction to stop() at low rates.
    static constexpr std::int64_t kMaxSleepNs = 50'000'000;

private:
    void run();
    void set_state(DeviceState s, std::string message = {});

    DeviceInfo info_;
    DeviceContext ctx_;
    mutable std::mutex mu_;  // guards model_
    SimModel model_;
    SimConfig initial_;  // for the controls' defaults
    DeviceStatusCell status_;
    std::int64_t start_ns_ = 0;
    std::int64_t batch_ns_;    // shortest period between wake-ups (SimConfig::batch_ms)
    std::vector<Sample> due_;  // one wake-up's samples, pushed together
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> samples_{0};
    std::atomic<std::uint64_t> wakeups_{0};
    std::thread thread_;
};

/// Registry factory for "sim:?key=value...".
std::unique_ptr<Device> make_sim_device(const DeviceUri& uri);

}  // namespace imud
