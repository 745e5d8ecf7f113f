// The `replay:` device: plays an IMU log (devices/log_csv.hpp formats) back as a live device,
// in real time, N times faster, or as fast as the consumer takes it. The path may also be a
// folder of one device's capture files (imud's [capture]): they play in name order as one stream.
#pragma once

#include <atomic>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "devices/device.hpp"
#include "devices/status_cell.hpp"

namespace imud {

struct DeviceUri;
class ImuLogReader;

struct ReplayConfig {
    std::string path;   ///< the log file or capture folder, made absolute by from_uri()
    double speed = 1;   ///< time scale: 1 = real time, 10 = ten times faster; 0 = max
    bool loop = false;  ///< start over at the end (seq and time keep increasing)

    bool max_speed() const { return speed == 0; }
    /// replay:/path/log.csv[?speed=1|N|max&loop=0|1]. Throws UriError.
    static ReplayConfig from_uri(const DeviceUri& uri);
};

class ReplayDevice final : public Device {
public:
    ReplayDevice(const ReplayConfig& config, std::string uri);
    ~ReplayDevice() override;

    const DeviceInfo& info() const override { return info_; }
    /// Opens the file and reads its header; throws DeviceError (path + strerror, or the
    /// log format error "file:line:col: ...").
    void start(const DeviceContext& ctx) override;
    void stop() override;
    DeviceStatus status() const override;
    /// samples, lines_bad, loops.
    std::map<std::string, std::uint64_t> stats() const override;

    /// Malformed lines reported through on_status; later ones are only counted.
    static constexpr std::uint64_t kReportedBadLines = 20;
    /// This many malformed lines in a row end the replay (state failed): not an IMU log.
    static constexpr std::uint64_t kMaxConsecutiveBad = 10000;

private:
    void open();                        // (re)opens the first file and its reader
    void open_file(std::size_t index);  // files_[index]
    bool read(Sample& s);               // next good row of the set; false at its end
    bool read_row(Sample& s);           // next good row of this file; false at its end
    void join_seam(Sample& s);          // keeps time increasing from file to file
    void run();
    bool emit(Sample s);  // false when the replay must stop
    void set_state(DeviceState st, std::string message = {});
    void report_bad(const std::string& message);

    ReplayConfig cfg_;
    DeviceInfo info_;
    DeviceContext ctx_;
    DeviceStatusCell status_;

    std::vector<std::string> files_;  // the log, or a capture folder's files in name order
    std::size_t file_index_ = 0;
    std::int64_t seam_offset_ns_ = 0;  // added to the current file's times
    std::int64_t last_read_ns_ = 0;
    bool have_read_ = false;
    std::unique_ptr<std::istream> file_;
    std::unique_ptr<ImuLogReader> reader_;
    std::vector<Sample> pending_;         // read ahead by start()
    std::vector<std::string> early_bad_;  // malformed lines met by start(), reported by run()
    std::int64_t start_ns_ = 0;           // CLOCK_MONOTONIC of the first sample
    std::int64_t file_t0_ns_ = 0;         // log time of the first sample
    std::int64_t loop_offset_ns_ = 0;     // log time added per completed loop
    std::int64_t last_file_t_ns_ = 0;
    std::uint64_t seq_ = 0;
    std::uint64_t consecutive_bad_ = 0;
    std::int64_t last_wake_ns_ = 0;
    bool in_thread_ = false;  // set by run(): bad-line reports go out directly from then on

    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> samples_{0}, lines_bad_{0}, loops_{0};
    std::thread thread_;
};

/// Registry factory for "replay:/path/log.csv?...".
std::unique_ptr<Device> make_replay_device(const DeviceUri& uri);

}  // namespace imud
