#include "devices/busdev/bus_device.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <utility>

#include "devices/mono_clock.hpp"
#include "devices/text.hpp"

namespace imud {
namespace {

constexpr std::size_t kMaxEventsPerRead = 64;  // drained per wake-up; the v1 kfifo holds 16

reader::Liveness liveness(const BusLoopOptions& o, bool drdy) {
    // Without a data-ready line every poll tick reads the chip: there is no silence to notice.
    return {o.reconnect_s, drdy ? o.silent_after_s : 0};
}

}  // namespace

std::vector<std::int64_t> bus_sample_times(std::size_t n, std::span<const std::int64_t> events,
                                           std::int64_t read_ns, double period_ns) {
    std::vector<std::int64_t> t(n);
    if (n == 0) return t;
    const std::size_t k = std::min(n, events.size());
    // The newest k samples take the newest k edge times, one for one.
    for (std::size_t j = 0; j < k; ++j) t[n - 1 - j] = events[events.size() - 1 - j];
    const std::int64_t anchor = k > 0 ? t[n - k] : read_ns;
    const std::size_t rest = k > 0 ? n - k : n - 1;  // samples older than the anchor
    if (k == 0) t[n - 1] = read_ns;
    for (std::size_t m = 1; m <= rest; ++m)
        t[n - (k > 0 ? k : 1) - m] =
            anchor - static_cast<std::int64_t>(period_ns * static_cast<double>(m));
    return t;
}

BusDevice::BusDevice(DeviceInfo info, BusLoopOptions options, ChipFactory make_chip,
                     EventFactory make_events)
    : info_(std::move(info)),
      opts_(options),
      make_chip_(std::move(make_chip)),
      make_events_(std::move(make_events)),
      job_fd_(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)),
      loop_(*this, liveness(opts_, static_cast<bool>(make_events_))) {}

BusDevice::~BusDevice() {
    stop();
    if (job_fd_ >= 0) ::close(job_fd_);
}

void BusDevice::probe_and_replay(chips::ChipDriver& chip) {
    chip.restore_state(saved_state());  // the newest the chip had (a reconnect), else the file's
    chip.probe();
    std::vector<std::pair<std::string, ControlValue>> saved;
    {
        std::lock_guard lock(chip_mu_);
        saved = saved_;
    }
    for (const auto& [name, value] : saved) chip.set_control(name, value);
}

BusDevice::Opened BusDevice::open_all() {
    Opened o;
    o.chip = make_chip_();
    probe_and_replay(*o.chip);
    if (make_events_) o.events = make_events_();
    return o;
}

void BusDevice::install(Opened o) {
    std::lock_guard lock(chip_mu_);
    chip_ = std::move(o.chip);
    controls_ = chip_->controls();
    events_ = std::move(o.events);
}

void BusDevice::start(const DeviceContext& ctx) {
    if (loop_.started()) throw DeviceError(info_.driver + ": already started");
    install(open_all());  // a missing node or a wrong chip is the caller's error, at once
    info_.model = chip_->model();
    info_.has_mag = chip_->has_mag();
    info_.rate_hz = chip_->odr_hz();
    loop_.start(ctx, join(chip_->take_warnings(), "; "));  // what the probe found odd
}

void BusDevice::stop() {
    loop_.stop();
    fail_self_test(info_.uri + ": the device was stopped before its self-test ran");
}

std::map<std::string, std::uint64_t> BusDevice::stats() const {
    std::map<std::string, std::uint64_t> s;
    {
        std::lock_guard lock(stats_mu_);
        s = chip_stats_;
    }
    s["samples"] = loop_.samples();
    s["reads"] = reads_.load();
    s["bus_errors"] = bus_errors_.load();
    s["missed_interrupts"] = missed_.load();
    s["fifo_overflows"] = overflows_.load();
    s["reconnects"] = loop_.reconnects();
    s["drdy_clock_mismatch"] = clock_mismatch_.load();
    return s;
}

// The chip lock, or (while the reader holds it for a self-test, a second or two) none: the
// server thread answers from the snapshot then instead of waiting.
std::unique_lock<std::mutex> BusDevice::lock_unless_testing() const {
    std::unique_lock lock(chip_mu_, std::try_to_lock);
    while (!lock.owns_lock()) {
        if (st_running_.load()) return lock;
        std::this_thread::sleep_for(std::chrono::microseconds(50));  // a read: microseconds
        lock.try_lock();
    }
    return lock;
}

std::vector<ControlInfo> BusDevice::controls() const {
    const auto lock = lock_unless_testing();
    if (!lock.owns_lock()) {
        std::lock_guard st(st_mu_);
        return st_controls_;
    }
    return chip_ ? chip_->controls() : controls_;
}

ControlValue BusDevice::get_control(const std::string& name) const {
    const auto lock = lock_unless_testing();
    if (!lock.owns_lock()) {
        std::lock_guard st(st_mu_);
        for (const auto& [n, v] : st_values_)
            if (n == name) return v;
        find_control(st_controls_, name);  // throws, naming the known controls
        throw DeviceError(info_.uri + ": control '" + name + "' cannot be read now");
    }
    if (chip_) return chip_->get_control(name);
    for (const auto& [n, v] : saved_)
        if (n == name) return v;
    throw DeviceError(info_.uri + ": the device is not there now; control '" + name +
                      "' cannot be read");
}

void BusDevice::set_control(const std::string& name, const ControlValue& value) {
    const auto lock = lock_unless_testing();
    if (!lock.owns_lock())
        throw DeviceError(info_.uri + ": the chip is running its self-test; set '" + name +
                          "' again in a few seconds");
    if (!chip_)
        throw DeviceError(info_.uri + ": the device is not there now; set '" + name +
                          "' again when it is back");
    chip_->set_control(name, value);
    auto it =
        std::find_if(saved_.begin(), saved_.end(), [&](const auto& p) { return p.first == name; });
    if (it != saved_.end()) saved_.erase(it);
    saved_.emplace_back(name, value);
    controls_ = chip_->controls();
    info_.rate_hz = chip_->odr_hz();
}

std::string BusDevice::saved_state() const {
    std::lock_guard lock(stats_mu_);
    return chip_state_;
}

void BusDevice::restore_state(const std::string& state) {
    std::lock_guard lock(stats_mu_);
    chip_state_ = state;
}

void BusDevice::close() {
    {
        std::lock_guard lock(chip_mu_);
        chip_.reset();
        events_.reset();
        next_poll_ns_ = 0;
    }
    fail_self_test(info_.uri + ": the device went away before its self-test ran");
}

reader::Reopen BusDevice::reopen() {
    Opened o;
    try {
        o.chip = make_chip_();
    } catch (const std::exception&) {
        return reader::Reopen::absent();  // the node is still gone; the state already says so
    }
    try {
        probe_and_replay(*o.chip);
    } catch (const bus::BusError&) {
        return reader::Reopen::absent();  // there, but not answering yet
    } catch (const std::exception& e) {
        // The node is back but holds another chip (or refuses the configuration): retrying
        // will not help.
        return reader::Reopen::refused(e.what());
    }
    try {
        if (make_events_) o.events = make_events_();
    } catch (const std::exception&) {
        return reader::Reopen::absent();  // the data-ready line is not back yet
    }
    const std::string warnings = join(o.chip->take_warnings(), "; ");
    install(std::move(o));
    return reader::Reopen::opened({}, warnings);
}

std::string BusDevice::silent_what() const {
    return "data-ready edge on " + (events_ ? events_->name() : std::string("the drdy line"));
}

std::string BusDevice::silent_hint() const {
    return "wrong line or edge, or the chip's interrupt is off?";
}

std::int64_t BusDevice::wait(std::int64_t now_ns, std::vector<int>& fds) {
    if (events_) {
        fds.push_back(events_->fd());
        fds.push_back(job_fd_);  // last: read_once looks there first
        return reader::kNever;
    }
    fds.push_back(job_fd_);
    double hz = opts_.poll_hz;
    if (hz <= 0) {
        std::lock_guard lock(chip_mu_);
        hz = chip_->odr_hz();
    }
    poll_period_ns_ = static_cast<std::int64_t>(1e9 / std::max(hz, 0.01));
    if (next_poll_ns_ == 0 || next_poll_ns_ < now_ns - poll_period_ns_)
        next_poll_ns_ = now_ns;  // behind: do not burst to catch up
    return next_poll_ns_;
}

reader::ReadResult BusDevice::read_once(std::span<const short> revents, std::int64_t,
                                        std::vector<Sample>& out) {
    try {
        if (!revents.empty() && revents.back() != 0) {
            run_self_test();
            return {true, false, {}};
        }
        std::vector<std::int64_t> events;
        if (events_) {
            // Edges that queued up while we were busy belong to samples the FIFO holds now.
            while (events.size() < kMaxEventsPerRead) {
                const auto e = events_->wait(std::chrono::nanoseconds(0));
                if (!e) break;
                events.push_back(*e);
            }
            if (events.empty()) return {};
        } else {
            next_poll_ns_ += poll_period_ns_;
        }
        read_chip(events, out);
        return {true, false, {}};
    } catch (const std::exception& e) {
        // BusError (EIO, ENXIO, ENODEV: the adapter or chip went away) or the data-ready line
        // failing: the loop closes everything and reopens and re-probes later.
        ++bus_errors_;
        return {false, true, e.what()};
    }
}

void BusDevice::read_chip(std::vector<std::int64_t>& events, std::vector<Sample>& out) {
    chips::ChipReadResult r;
    double odr = 0;
    std::map<std::string, std::uint64_t> cstats;
    std::string cstate;
    {
        std::lock_guard lock(chip_mu_);
        r = chip_->read(out);
        odr = chip_->odr_hz();
        cstats = chip_->stats();
        cstate = chip_->saved_state();
    }
    const std::int64_t read_ns = mono_ns();
    {
        std::lock_guard lock(stats_mu_);
        chip_stats_ = std::move(cstats);
        if (!cstate.empty()) chip_state_ = std::move(cstate);
    }
    ++reads_;
    if (r.fifo_overflow) ++overflows_;
    out.resize(std::min(out.size(), r.samples));
    if (!events.empty() && out.size() > events.size()) missed_ += out.size() - events.size();
    // v1 GPIO events are CLOCK_MONOTONIC from Linux 5.7 on, CLOCK_REALTIME before; a time in
    // the future of our monotonic clock means the latter, so fall back to the read time.
    if (!events.empty() && events.back() > read_ns) {
        ++clock_mismatch_;
        events.clear();
    }
    const auto times = bus_sample_times(out.size(), events, read_ns, odr > 0 ? 1e9 / odr : 0);
    for (std::size_t i = 0; i < out.size(); ++i) out[i].t_ns = times[i];
}

void BusDevice::self_test(SelfTestDone done) {
    if (job_fd_ < 0) throw DeviceError(info_.uri + ": cannot hand a self-test to the reader");
    {
        std::lock_guard lock(job_mu_);
        if (st_busy_) throw DeviceError(info_.uri + ": a self-test is already running");
    }
    {
        const auto lock = lock_unless_testing();
        if (lock.owns_lock() && !chip_)
            throw DeviceError(info_.uri + ": the device is not there now; no self-test");
    }
    {
        std::lock_guard lock(job_mu_);
        if (st_busy_) throw DeviceError(info_.uri + ": a self-test is already running");
        pending_test_ = std::move(done);
        st_busy_ = true;
    }
    const std::uint64_t one = 1;
    if (::write(job_fd_, &one, sizeof one) < 0) {
        // Only a counter overflow fails, and then it is readable anyway.
    }
}

// Reader thread, under the chip lock: what controls() and get_control() answer meanwhile.
void BusDevice::snapshot_controls() {
    std::vector<std::pair<std::string, ControlValue>> values;
    const auto list = chip_->controls();
    for (const auto& c : list) {
        try {
            values.emplace_back(c.name, chip_->get_control(c.name));
        } catch (const std::exception&) {  // unreadable: listed, without a value
        }
    }
    std::lock_guard st(st_mu_);
    st_controls_ = list;
    st_values_ = std::move(values);
}

void BusDevice::fail_self_test(const std::string& why) {
    SelfTestDone done;
    {
        std::lock_guard lock(job_mu_);
        done = std::exchange(pending_test_, {});
    }
    if (!done) return;
    SelfTestResult r;
    r.chip = info_.model;
    r.error = why;
    finish_self_test(done, std::move(r));
}

void BusDevice::finish_self_test(const SelfTestDone& done, SelfTestResult r) {
    {
        std::lock_guard lock(job_mu_);
        st_busy_ = false;  // before the reply: its client may ask again at once
    }
    done(std::move(r));
}

// The chip core runs the procedure (a second or so) while nothing else touches it; its
// data-ready edges meanwhile belong to self-test samples and are dropped, and the poll clock
// restarts, so streaming resumes as after a control change.
void BusDevice::run_self_test() {
    std::uint64_t n = 0;
    if (::read(job_fd_, &n, sizeof n) < 0) {
        // EAGAIN: woken spuriously; the pending job (if any) runs anyway.
    }
    SelfTestDone done;
    {
        std::lock_guard lock(job_mu_);
        done = std::exchange(pending_test_, {});
    }
    if (!done) return;
    SelfTestResult r;
    try {
        std::lock_guard lock(chip_mu_);
        snapshot_controls();
        st_running_ = true;  // from here the server thread answers from the snapshot
        struct Done {
            std::atomic<bool>& flag;
            ~Done() { flag = false; }
        } clear{st_running_};
        r = chip_->self_test();
        controls_ = chip_->controls();
    } catch (const std::exception& e) {
        r = {};
        r.chip = info_.model;
        r.error = e.what();
        if (dynamic_cast<const bus::BusError*>(&e)) {
            finish_self_test(done, std::move(r));
            throw;  // the bus failed: the loop closes and reconnects as after a failed read
        }
    }
    if (events_)
        while (events_->wait(std::chrono::nanoseconds(0))) {
        }
    next_poll_ns_ = 0;
    finish_self_test(done, std::move(r));
}

}  // namespace imud
