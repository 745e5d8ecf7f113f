// The flight recorder: every raw sample of the captured devices (before mount and estimator)
// to rotating CSV files (daemon/capture_files.hpp), one set per device. The estimator thread
// only queues (record(): a short lock, never I/O); a writer thread of its own writes. When the
// queue is full (a stalled disk) or writing fails (ENOSPC, EIO), records are dropped and counted
// per device; the failure is logged once and writing is retried every second.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/capture_config.hpp"
#include "daemon/capture_files.hpp"
#include "devices/sample.hpp"

namespace imud {

struct DeviceView;

class Capture {
public:
    /// What ?CAPTURE and DEVICES show of one device.
    struct DeviceStats {
        std::string state;        ///< "writing", "failed" (see error) or "stopped"
        std::string file;         ///< the file being written (or the last one), "" before the first
        std::uint64_t bytes = 0;  ///< of that file
        std::uint64_t records = 0;  ///< written since start()
        std::uint64_t dropped = 0;  ///< lost since start(): queue full or writing failed
        std::uint64_t files = 0;    ///< opened since start()
        std::string error;          ///< the last failure, "" while writing works
    };

    /// `capacity`: records queued at most (beyond, they are dropped).
    explicit Capture(std::size_t capacity = kDefaultCapacity);
    ~Capture();
    Capture(const Capture&) = delete;
    Capture& operator=(const Capture&) = delete;

    /// Starts capturing (a running capture is stopped first). Creates cfg.dir; throws
    /// std::runtime_error when it cannot be created or written (nothing changes then).
    void start(const CaptureConfig& cfg);
    /// Writes what is queued, closes the files. Harmless when not running.
    void stop();
    bool running() const;
    /// The running settings, or the last ones (set_defaults, start).
    CaptureConfig config() const;
    /// Remembers settings without starting (ignored while running).
    void set_defaults(const CaptureConfig& cfg);

    /// Estimator thread: queues one raw sample of `device` with its wall-clock time (ns since
    /// the epoch, 0 = unknown). Never blocks on I/O.
    void record(const std::string& device, const Sample& s, std::int64_t realtime_ns);
    /// Adds the capture state and dropped count to a device's view (DEVICES); nothing for a
    /// device that is not captured.
    void describe(DeviceView& v) const;
    /// Every device seen since start(), by name.
    std::map<std::string, DeviceStats> stats() const;

    static constexpr std::size_t kDefaultCapacity = 1u << 15;
    static constexpr std::int64_t kRetryNs = 1'000'000'000;  // after a failure
    static constexpr std::int64_t kSyncNs = 1'000'000'000;   // fdatasync of the open files

private:
    struct Dev {
        std::string name;
        bool wanted = false;
        DeviceStats stats;
    };
    struct Writer {  // the writer thread's own, per device
        std::unique_ptr<CaptureFiles> files;
        std::int64_t retry_at_ns = 0;  // after a failure: drop until then
        bool failing = false;
    };

    void stop_locked();  // under control_mu_
    void run();
    void write_batch(std::vector<CaptureRecord>& batch);
    void write_device(std::uint32_t dev, std::span<const CaptureRecord> records);
    std::uint32_t device_index_locked(const std::string& name);

    const std::size_t capacity_;
    std::mutex control_mu_;  // start() and stop() one at a time (server and main thread)
    mutable std::mutex mu_;
    std::condition_variable cv_;
    CaptureConfig cfg_;
    bool running_ = false, stop_ = false;
    std::vector<CaptureRecord> queue_;
    std::vector<Dev> devs_;  // index = CaptureRecord::device
    std::map<std::string, std::uint32_t> index_;
    std::vector<Writer> writers_;  // the writer thread's; cleared by start()
    std::thread thread_;
};

}  // namespace imud
