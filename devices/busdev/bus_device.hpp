// The `i2c:` and `spi:` devices: one chip driver (devices/chips/) on an I2cBus or SpiBus, read by
// its own thread either on each data-ready edge (drdy=, a GPIO line) or by polling.
//   i2c:/dev/i2c-1?chip=mpu9250[&addr=0x68][&drdy=gpiochip0:17[&edge=rising|falling|both]]
//       [&rate=HZ][&reconnect=S][&<the chip's own keys>]
//   spi:/dev/spidev0.0?chip=mpu9250[&speed=1000000][&mode=0][&aux=/dev/spidev0.1][&drdy=...]
//       [&rate=HZ][&reconnect=S][&<the chip's own keys>]
// Time stamps [ns, CLOCK_MONOTONIC]: with drdy the kernel's edge time is the time of the newest
// sample a read returns, older ones of the same read are spaced back by 1/ODR; a read that
// returns more samples than edges were pending counts the difference as missed_interrupts.
// Without drdy the chip is polled at `rate` (default: its ODR) and the newest sample is stamped
// with the time of the read. A bus error (the node or chip went away) reports `vanished`, closes
// everything and reopens and re-probes every `reconnect` seconds, replaying the controls that
// were set; a wrong chip on re-probe is `failed`.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <vector>

#include "devices/bus/spi_bus.hpp"
#include "devices/chips/chip_driver.hpp"
#include "devices/device.hpp"
#include "devices/gpio/data_ready.hpp"
#include "devices/reader/reader_loop.hpp"
#include "devices/uri.hpp"

namespace imud {

/// What an `i2c:` or `spi:` URI asks for (devices/busdev/bus_config.cpp).
struct BusDeviceConfig {
    bool spi = false;                        ///< scheme spi: (else i2c:)
    std::string path;                        ///< /dev/i2c-1, /dev/spidev0.0
    const chips::ChipEntry* chip = nullptr;  ///< the `chip=` row of the chip table
    std::uint8_t address = 0;                ///< I2C 7-bit address (default: the chip's)
    bus::SpiSettings spi_settings;           ///< speed= [Hz], mode= (SPI only)
    std::string aux_path;                    ///< aux= second chip select (SPI only), "" = none
    std::optional<gpio::DrdySpec> drdy;      ///< drdy= and edge=
    double poll_hz = 0;                      ///< rate=: poll rate without drdy, 0 = the ODR
    double reconnect_s = 1;                  ///< reconnect=: retry period after a bus error
    std::map<std::string, std::string> chip_options;  ///< the chip's own keys from the URI

    /// Parses and checks every key (the union of the backend's and the chip's own keys);
    /// throws UriError naming the URI and the offending key. `table` is the chip table to look
    /// `chip=` up in (tests pass their own).
    static BusDeviceConfig from_uri(const DeviceUri& uri,
                                    const std::vector<chips::ChipEntry>& table);
    static BusDeviceConfig from_uri(const DeviceUri& uri);
};

/// How the reader loop runs (from BusDeviceConfig; tests set it directly).
struct BusLoopOptions {
    double poll_hz = 0;         ///< poll rate without an event source [Hz], 0 = the chip's ODR
    double reconnect_s = 1;     ///< retry period after a bus error [s]
    double silent_after_s = 5;  ///< no data-ready edge this long: state `silent`
};

/// The time stamps [ns] of `n` samples (oldest first) read after the data-ready edges `events`
/// (oldest first): the newest samples take the newest edge times one for one, samples older
/// than the oldest edge are spaced back from it by `period_ns`. Without events, the newest sample
/// takes `read_ns`. Pure; the loop makes the result strictly increasing across reads.
std::vector<std::int64_t> bus_sample_times(std::size_t n, std::span<const std::int64_t> events,
                                           std::int64_t read_ns, double period_ns);

class BusDevice final : public Device, private reader::Source {
public:
    /// Makes the chip driver on a freshly opened bus (throws BusError when the bus is not
    /// there). Called at start() and for every reconnect; probe() is called by the device.
    using ChipFactory = std::function<std::unique_ptr<chips::ChipDriver>()>;
    /// Opens the data-ready source; empty: poll.
    using EventFactory = std::function<std::unique_ptr<gpio::EventSource>()>;

    /// `info` carries uri, driver, path and stable_id; model, has_mag and rate_hz are filled in
    /// from the chip at start().
    BusDevice(DeviceInfo info, BusLoopOptions options, ChipFactory make_chip,
              EventFactory make_events = {});
    ~BusDevice() override;

    const DeviceInfo& info() const override { return info_; }
    /// Opens the bus, probes the chip (a missing node or a wrong chip throws DeviceError), opens
    /// the data-ready line and starts the reader thread.
    void start(const DeviceContext& ctx) override;
    void stop() override;
    DeviceStatus status() const override { return loop_.status(); }
    /// samples, reads, bus_errors, missed_interrupts, fifo_overflows, reconnects,
    /// drdy_clock_mismatch, and the chip's own counters.
    std::map<std::string, std::uint64_t> stats() const override;

    /// The chip's controls; while the chip is gone, the last list seen.
    std::vector<ControlInfo> controls() const override;
    ControlValue get_control(const std::string& name) const override;
    /// Forwarded to the chip under the lock the reader holds while reading; remembered and
    /// replayed after a reconnect. Throws DeviceError while the device is vanished.
    void set_control(const std::string& name, const ControlValue& value) override;

    /// The chip's saved_state() as of its last read; before that, what restore_state() gave.
    std::string saved_state() const override;
    /// Given to the chip before every probe (start and each reconnect).
    void restore_state(const std::string& state) override;

    /// Hands the chip's self-test to the reader thread (an eventfd it polls with the data-ready
    /// line), which runs it under the chip lock between two reads, calls `done`, drops the
    /// data-ready edges of the test and streams on. Throws DeviceError while the device is not
    /// there or a self-test is pending. A device stopped or gone meanwhile gets `done` with an
    /// error.
    void self_test(SelfTestDone done) override;

private:
    struct Opened {
        std::unique_ptr<chips::ChipDriver> chip;
        std::unique_ptr<gpio::EventSource> events;
    };
    void probe_and_replay(chips::ChipDriver& chip);  // probe, then the controls set so far
    Opened open_all();  // factory, probe, replayed controls, events; throws
    void install(Opened o);
    void read_chip(std::vector<std::int64_t>& events, std::vector<Sample>& out);
    void run_self_test();                         // reader thread, when job_fd_ is readable
    void fail_self_test(const std::string& why);  // the pending one, if any
    void finish_self_test(const SelfTestDone& done, SelfTestResult r);
    void snapshot_controls();  // reader thread, under chip_mu_, before a self-test
    std::unique_lock<std::mutex> lock_unless_testing() const;  // unlocked: a test runs

    // reader::Source: the data-ready fd or the next poll tick, one chip read, re-probe.
    std::int64_t wait(std::int64_t now_ns, std::vector<int>& fds) override;
    reader::ReadResult read_once(std::span<const short> revents, std::int64_t now_ns,
                                 std::vector<Sample>& out) override;
    reader::Reopen reopen() override;
    void close() override;
    std::string silent_what() const override;
    std::string silent_hint() const override;

    DeviceInfo info_;
    BusLoopOptions opts_;
    ChipFactory make_chip_;
    EventFactory make_events_;

    mutable std::mutex chip_mu_;  // guards chip_, controls_, saved_ (reader vs. set_control)
    std::unique_ptr<chips::ChipDriver> chip_;
    std::vector<ControlInfo> controls_;
    std::vector<std::pair<std::string, ControlValue>> saved_;  // in the order they were set
    std::unique_ptr<gpio::EventSource> events_;  // reader thread only (and start/stop)

    mutable std::mutex stats_mu_;  // guards chip_stats_, chip_state_
    std::map<std::string, std::uint64_t> chip_stats_;
    std::string chip_state_;  // the chip's saved_state(), or the one restored
    std::atomic<std::uint64_t> reads_{0}, bus_errors_{0}, missed_{0}, overflows_{0},
        clock_mismatch_{0};

    int job_fd_ = -1;    // eventfd: a self-test is waiting for the reader thread
    std::mutex job_mu_;  // guards pending_test_, st_busy_
    SelfTestDone pending_test_;
    bool st_busy_ = false;                  // asked for and not answered yet
    std::atomic<bool> st_running_{false};   // the reader holds chip_mu_ for the test
    mutable std::mutex st_mu_;              // guards st_controls_, st_values_
    std::vector<ControlInfo> st_controls_;  // controls() while a test runs
    std::vector<std::pair<std::string, ControlValue>> st_values_;

    // reader-thread state
    std::int64_t next_poll_ns_ = 0;
    std::int64_t poll_period_ns_ = 0;
    reader::Loop loop_;  // last: its thread uses everything above
};

/// The device an `i2c:` or `spi:` URI names, with `chip=` looked up in `table` (tests pass
/// their own). Throws UriError; the bus is opened by start().
std::unique_ptr<Device> make_bus_device(const DeviceUri& uri,
                                        const std::vector<chips::ChipEntry>& table);
std::unique_ptr<Device> make_i2c_device(const DeviceUri& uri);
std::unique_ptr<Device> make_spi_device(const DeviceUri& uri);

}  // namespace imud
