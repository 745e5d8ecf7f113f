#include "daemon/capture.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "daemon/device_json.hpp"
#include "daemon/log.hpp"
#include "devices/mono_clock.hpp"

namespace imud {

Capture::Capture(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

Capture::~Capture() { stop(); }

void Capture::start(const CaptureConfig& cfg) {
    std::lock_guard control(control_mu_);
    if (!cfg.enabled()) throw std::runtime_error("capture: no directory given");
    std::error_code ec;
    std::filesystem::create_directories(cfg.dir, ec);
    if (ec) throw std::runtime_error("capture: cannot create " + cfg.dir + ": " + ec.message());
    if (::access(cfg.dir.c_str(), W_OK | X_OK) != 0)
        throw std::runtime_error("capture: cannot write to " + cfg.dir + ": " +
                                 std::error_code(errno, std::generic_category()).message());
    stop_locked();
    std::lock_guard lock(mu_);
    cfg_ = cfg;
    devs_.clear();
    index_.clear();
    queue_.clear();
    queue_.reserve(capacity_);
    writers_.clear();
    running_ = true;
    stop_ = false;
    thread_ = std::thread([this] { run(); });
}

void Capture::stop() {
    std::lock_guard control(control_mu_);
    stop_locked();
}

void Capture::stop_locked() {
    {
        std::lock_guard lock(mu_);
        if (!thread_.joinable()) return;
        stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
    std::lock_guard lock(mu_);
    running_ = false;
    for (auto& d : devs_)
        if (d.wanted) d.stats.state = "stopped";
}

bool Capture::running() const {
    std::lock_guard lock(mu_);
    return running_;
}

CaptureConfig Capture::config() const {
    std::lock_guard lock(mu_);
    return cfg_;
}

void Capture::set_defaults(const CaptureConfig& cfg) {
    std::lock_guard lock(mu_);
    if (!running_) cfg_ = cfg;
}

std::uint32_t Capture::device_index_locked(const std::string& name) {
    auto it = index_.find(name);
    if (it != index_.end()) return it->second;
    const auto i = static_cast<std::uint32_t>(devs_.size());
    Dev d;
    d.name = name;
    d.wanted = cfg_.wants(name);
    d.stats.state = "writing";
    devs_.push_back(std::move(d));
    index_.emplace(name, i);
    return i;
}

void Capture::record(const std::string& device, const Sample& s, std::int64_t realtime_ns) {
    bool wake = false;
    {
        std::lock_guard lock(mu_);
        if (!running_ || stop_) return;
        const std::uint32_t i = device_index_locked(device);
        if (!devs_[i].wanted) return;
        if (queue_.size() >= capacity_) {
            ++devs_[i].stats.dropped;  // the writer is behind (a stalled disk): drop, count
            return;
        }
        queue_.push_back({i, s, realtime_ns});
        wake = queue_.size() == capacity_ / 2;
    }
    if (wake) cv_.notify_one();
}

void Capture::describe(DeviceView& v) const {
    std::lock_guard lock(mu_);
    auto it = index_.find(v.name);
    if (it == index_.end() || !devs_[it->second].wanted) {
        if (running_ && cfg_.wants(v.name)) v.capture = "writing";  // no sample yet
        return;
    }
    v.capture = devs_[it->second].stats.state;
    v.capture_dropped = devs_[it->second].stats.dropped;
}

std::map<std::string, Capture::DeviceStats> Capture::stats() const {
    std::lock_guard lock(mu_);
    std::map<std::string, DeviceStats> out;
    for (const auto& d : devs_)
        if (d.wanted) out.emplace(d.name, d.stats);
    return out;
}

// Wakes every 100 ms (or when the queue is half full), takes the whole queue and writes it:
// each write(2) is a batch of whole rows, so a crash leaves at most one batch unwritten.
void Capture::run() {
    std::vector<CaptureRecord> batch;
    batch.reserve(capacity_);
    for (;;) {
        bool last = false;
        {
            std::unique_lock lock(mu_);
            cv_.wait_for(lock, std::chrono::milliseconds(100),
                         [&] { return stop_ || queue_.size() >= capacity_ / 2; });
            batch.swap(queue_);
            last = stop_;
        }
        write_batch(batch);
        batch.clear();
        if (last) break;
    }
    for (auto& w : writers_) w.files.reset();  // closes (fsync) every file
}

void Capture::write_batch(std::vector<CaptureRecord>& batch) {
    // Per device, in arrival order (stable: each device's rows stay in seq order).
    std::stable_sort(
        batch.begin(), batch.end(),
        [](const CaptureRecord& a, const CaptureRecord& b) { return a.device < b.device; });
    for (std::size_t b = 0; b < batch.size();) {
        std::size_t e = b;
        while (e < batch.size() && batch[e].device == batch[b].device) ++e;
        write_device(batch[b].device, std::span(batch).subspan(b, e - b));
        b = e;
    }
    const std::int64_t now = mono_ns();
    for (auto& w : writers_)
        if (w.files) w.files->sync(now, kSyncNs);
}

void Capture::write_device(std::uint32_t dev, std::span<const CaptureRecord> records) {
    if (writers_.size() <= dev) writers_.resize(dev + 1);
    Writer& w = writers_[dev];
    std::string name;
    CaptureConfig cfg;
    {
        std::lock_guard lock(mu_);
        name = devs_[dev].name;
        cfg = cfg_;
    }
    const std::int64_t now = mono_ns();
    std::size_t written = 0;
    std::string error;
    if (w.failing && now < w.retry_at_ns) {
        error = "";  // still waiting to retry: drop without trying
    } else {
        if (!w.files)
            w.files = std::make_unique<CaptureFiles>(cfg.dir, name, cfg.max_bytes, cfg.max_files,
                                                     cfg.gzip);
        written = w.files->write(records, error);
        // Rare (the disk filled while compressing): the plain file stays, readable as it is.
        if (std::string why = w.files->take_compress_error(); !why.empty())
            log::warn("capture of " + name + ": " + why + "; the file stays uncompressed");
    }
    const bool failed = written < records.size();
    if (failed && !error.empty()) {
        if (!w.failing)
            log::warn("capture of " + name + ": " + error +
                      "; dropping its records until writing works again");
        w.failing = true;
        w.retry_at_ns = now + kRetryNs;
    } else if (!failed && w.failing) {
        w.failing = false;
        log::info("capture of " + name + ": writing again (" + w.files->file() + ")");
    }
    std::lock_guard lock(mu_);
    DeviceStats& st = devs_[dev].stats;
    st.dropped += records.size() - written;
    if (!error.empty()) st.error = error;
    if (!w.failing) st.error.clear();
    st.state = w.failing ? "failed" : "writing";
    if (w.files) {
        st.file = w.files->file();
        st.bytes = w.files->bytes();
        st.records = w.files->records();
        st.files = w.files->files_opened();
    }
}

}  // namespace imud
