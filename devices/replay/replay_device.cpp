// Paced replay maps log time onto CLOCK_MONOTONIC: t = start + (t_log − t_log0)/speed, sleeping
// with absolute deadlines so the pace does not drift. At max speed the log's own spacing is kept
// (t = start + t_log − t_log0) so that estimates equal offline processing, and samples wait for
// queue space instead of being dropped.
#include "devices/replay/replay_device.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

#include "devices/log_csv.hpp"
#include "devices/log_file.hpp"
#include "devices/mono_clock.hpp"
#include "devices/replay/replay_files.hpp"
#include "devices/uri.hpp"

namespace imud {
namespace {

using namespace std::chrono_literals;

constexpr std::int64_t kMaxSleepNs = 50'000'000;  // bounds the reaction to stop()
// Paced replay emits what is due every 10 ms, as the sim's default batch_ms and a FIFO read at
// a watermark do: 100 wake-ups a second, not one per sample (issue 14).
constexpr std::int64_t kMinWakeNs = 10'000'000;

}  // namespace

ReplayDevice::ReplayDevice(const ReplayConfig& config, std::string uri) : cfg_(config) {
    info_.uri = std::move(uri);
    info_.driver = "replay";
    info_.path = cfg_.path;
    info_.stable_id = "replay-" + cfg_.path;
    info_.model = "log file";
}

ReplayDevice::~ReplayDevice() { stop(); }

void ReplayDevice::open() {
    files_ = replay_files(cfg_.path);
    seam_offset_ns_ = 0;
    have_read_ = false;
    open_file(0);
}

void ReplayDevice::open_file(std::size_t index) {
    reader_.reset();
    file_.reset();
    file_index_ = index;
    const std::string& path = files_.at(index);
    // A FIFO or a device node (/dev/zero) never ends, and opening a FIFO waits for a writer:
    // a log is a regular file. stat() does not open it.
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw DeviceError("replay: cannot open '" + path + "': not a regular file");
    try {
        file_ = open_log_file(path);  // plain, or a capture's closed .csv.gz
    } catch (const std::system_error& e) {
        throw DeviceError("replay: cannot open '" + path + "': " + std::strerror(e.code().value()));
    }
    try {
        reader_ = std::make_unique<ImuLogReader>(*file_, path);
    } catch (const LogError& e) {
        throw DeviceError(std::string("replay: ") + e.what());
    }
}

bool ReplayDevice::read(Sample& s) {
    while (true) {
        if (read_row(s)) {
            join_seam(s);
            return true;
        }
        // A crash (the capture's open file) leaves at most one torn line, at the end.
        if (!reader_->torn_last_line().empty()) {
            ++lines_bad_;
            report_bad("skipped torn last line: " + reader_->torn_last_line());
        }
        if (file_index_ + 1 >= files_.size()) return false;
        open_file(file_index_ + 1);
    }
}

// The files of a capture set follow each other; one from after a reboot starts at a smaller
// CLOCK_MONOTONIC time: shift it so the stream goes on one sample period later.
void ReplayDevice::join_seam(Sample& s) {
    s.t_ns += seam_offset_ns_;
    if (have_read_ && s.t_ns < last_read_ns_) {
        const std::int64_t step =
            info_.rate_hz > 0 ? static_cast<std::int64_t>(1e9 / info_.rate_hz) : 1'000'000;
        seam_offset_ns_ += last_read_ns_ + step - s.t_ns;
        s.t_ns = last_read_ns_ + step;
    }
    last_read_ns_ = s.t_ns;
    have_read_ = true;
}

bool ReplayDevice::read_row(Sample& s) {
    while (true) {
        const std::size_t line_before = reader_->line();
        try {
            if (!reader_->next(s)) return false;
            consecutive_bad_ = 0;
            return true;
        } catch (const LogError& e) {
            // A malformed line is skipped, not fatal: one bad row in an hour of data should
            // not end the recording. But a reader that no longer advances, or a file that is
            // nothing but errors, ends it.
            ++lines_bad_;
            ++consecutive_bad_;
            if (reader_->line() == line_before || consecutive_bad_ >= kMaxConsecutiveBad)
                throw DeviceError(std::string("replay: giving up: ") + e.what());
            report_bad(e.what());
        }
    }
}

void ReplayDevice::report_bad(const std::string& message) {
    const std::uint64_t n = lines_bad_.load();
    if (n > kReportedBadLines) return;
    std::string m = "skipped malformed line: " + message;
    if (n == kReportedBadLines) m += " (further malformed lines are only counted in lines_bad)";
    if (!in_thread_) {
        early_bad_.push_back(std::move(m));  // met in start(): reported from the device thread
        return;
    }
    set_state(DeviceState::running, std::move(m));
}

void ReplayDevice::start(const DeviceContext& ctx) {
    if (thread_.joinable()) throw DeviceError("replay: already started");
    if (!ctx.queue) throw DeviceError("replay: no sample queue given");
    ctx_ = ctx;
    open();
    pending_.clear();
    early_bad_.clear();
    // Read ahead two rows: the first fixes the time origin, both give the nominal rate.
    try {
        Sample s;
        while (pending_.size() < 2 && read(s)) pending_.push_back(s);
    } catch (const DeviceError&) {
        throw;
    } catch (const LogError& e) {
        throw DeviceError(std::string("replay: ") + e.what());  // e.g. no data rows at all
    }
    if (pending_.empty()) throw DeviceError("replay: '" + cfg_.path + "' has no valid data row");
    if (files_.size() > 1)
        info_.model = "capture set of " + std::to_string(files_.size()) + " logs";
    file_t0_ns_ = pending_.front().t_ns;
    last_file_t_ns_ = file_t0_ns_;
    if (pending_.size() == 2 && pending_[1].t_ns > pending_[0].t_ns)
        info_.rate_hz = 1e9 / static_cast<double>(pending_[1].t_ns - pending_[0].t_ns);
    info_.has_mag = reader_->has_mag_columns();
    stop_ = false;
    in_thread_ = false;
    seq_ = 0;
    loop_offset_ns_ = 0;
    start_ns_ = mono_ns();
    last_wake_ns_ = 0;
    thread_ = std::thread([this] { run(); });
}

void ReplayDevice::stop() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
}

void ReplayDevice::set_state(DeviceState st, std::string message) {
    status_.set(ctx_, st, std::move(message));
}

bool ReplayDevice::emit(Sample s) {
    last_file_t_ns_ = s.t_ns;
    const std::int64_t rel = s.t_ns - file_t0_ns_ + loop_offset_ns_;
    s.device = ctx_.slot;
    s.seq = seq_;
    if (cfg_.max_speed()) {
        s.t_ns = start_ns_ + rel;
        while (!ctx_.queue->push_wait(s, 100ms)) {
            if (stop_ || ctx_.queue->closed()) return false;
        }
    } else {
        s.t_ns = start_ns_ + static_cast<std::int64_t>(static_cast<double>(rel) / cfg_.speed);
        // Sleep until the sample is due; wake at most every kMinWakeNs, emit what is due then.
        while (!stop_) {
            const std::int64_t now = mono_ns();
            if (s.t_ns <= now) break;
            const std::int64_t wake =
                std::min(std::max(s.t_ns, last_wake_ns_ + kMinWakeNs), now + kMaxSleepNs);
            sleep_until_ns(wake);
            last_wake_ns_ = wake;
        }
        if (stop_) return false;
        ctx_.queue->push(s);
    }
    ++seq_;
    samples_.fetch_add(1, std::memory_order_relaxed);
    return true;
}

void ReplayDevice::run() {
    in_thread_ = true;
    set_state(DeviceState::running);
    for (auto& m : early_bad_) set_state(DeviceState::running, std::move(m));
    early_bad_.clear();
    try {
        std::uint64_t in_pass = 0;  // samples of the current pass through the file
        for (const Sample& s : pending_) {
            if (!emit(s)) return set_state(DeviceState::stopped);
            ++in_pass;
        }
        pending_.clear();
        while (true) {
            Sample s;
            while (read(s)) {
                if (!emit(s)) return set_state(DeviceState::stopped);
                ++in_pass;
            }
            if (!cfg_.loop) break;
            if (in_pass == 0)
                throw DeviceError("replay: '" + cfg_.path + "' has no valid data row any more");
            // Loop: time goes on by the file's length plus one mean sample period, so the
            // stream stays strictly increasing and evenly spaced across the seam.
            const std::int64_t span = last_file_t_ns_ - file_t0_ns_;
            const std::int64_t period =
                in_pass > 1 ? span / static_cast<std::int64_t>(in_pass - 1) : 0;
            loop_offset_ns_ += span + std::max<std::int64_t>(period, 1);
            loops_.fetch_add(1, std::memory_order_relaxed);
            in_pass = 0;
            open();
            if (stop_) return set_state(DeviceState::stopped);
        }
        set_state(DeviceState::ended,
                  "end of " + cfg_.path + " after " + std::to_string(seq_) + " samples");
    } catch (const std::exception& e) {
        set_state(DeviceState::failed, e.what());
    }
}

DeviceStatus ReplayDevice::status() const { return status_.get(); }

std::map<std::string, std::uint64_t> ReplayDevice::stats() const {
    return {
        {"samples", samples_.load()}, {"lines_bad", lines_bad_.load()}, {"loops", loops_.load()}};
}

std::unique_ptr<Device> make_replay_device(const DeviceUri& uri) {
    return std::make_unique<ReplayDevice>(ReplayConfig::from_uri(uri), uri.text);
}

}  // namespace imud
