#include "ipc/mqtt/mqtt_output.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include <mosquitto.h>
#include <nlohmann/json.hpp>

#include "ipc/mqtt/mosquitto_loader.hpp"

namespace imud::ipc::mqtt {

namespace {

using MqttClock = std::chrono::steady_clock;

std::once_flag mqtt_lib_once;

struct MqttJob {
    bool is_device = false;  ///< a DEVICE event line, else a sample message
    std::string device;      ///< sample: the device's name (SampleReport::device)
    const char* leaf = "";   ///< sample: "att", "imu", "bias"
    std::string payload;
};

/// Decimation of one device, on the estimator thread only.
struct MqttDecimation {
    double device_rate = -1;
    unsigned att = 0, bias = 0, imu = 0;
    /// A device that does not say its rate (0) is decimated by time instead: the t_ns of the
    /// last sample sent per stream.
    std::int64_t last_att = 0, last_bias = 0, last_imu = 0;
    bool sent_att = false, sent_bias = false, sent_imu = false;
};

/// What the worker knows of one device from its DEVICE events.
struct MqttKnownDevice {
    std::string line;  ///< the last DEVICE object, without '\n'
    HaDevice ha;
};

class MqttOutput final : public Output {
public:
    // The eventfd exists from the start: device events may be queued before start().
    explicit MqttOutput(MqttOptions o)
        : o_(std::move(o)), efd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
        if (efd_ < 0) throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
    }
    ~MqttOutput() override {
        stop();
        if (mosq_) mosquitto_destroy(mosq_);
        ::close(efd_);
    }

    std::string name() const override { return "mqtt"; }
    std::string target() const override {
        return std::string(o_.broker.tls ? "mqtts " : "mqtt ") + host_port(o_.broker);
    }

    void start() override {
        if (thread_.joinable()) return;
        std::call_once(mqtt_lib_once, [] { mosquitto_lib_init(); });
        mosq_ = mosquitto_new(o_.client_id.empty() ? nullptr : o_.client_id.c_str(), true, this);
        if (!mosq_)
            throw std::runtime_error(
                std::string("cannot create the MQTT client: ") +
                (*mosquitto_load_error() ? mosquitto_load_error() : std::strerror(errno)));
        check(mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311),
              "protocol version");
        if (!o_.username.empty() || !o_.password.empty())
            check(mosquitto_username_pw_set(mosq_,
                                            o_.username.empty() ? nullptr : o_.username.c_str(),
                                            o_.password.empty() ? nullptr : o_.password.c_str()),
                  "username");
        const std::string st = status_topic(o_.topic_prefix);
        check(mosquitto_will_set(mosq_, st.c_str(), 7, "offline", o_.qos, true), "will");
        if (o_.broker.tls) {
            const char* ca = o_.ca_file.empty() ? nullptr : o_.ca_file.c_str();
            check(mosquitto_tls_set(mosq_, ca, ca ? nullptr : "/etc/ssl/certs", nullptr, nullptr,
                                    nullptr),
                  "ca_file " + (ca ? o_.ca_file : std::string("/etc/ssl/certs")));
        }
        mosquitto_connect_callback_set(mosq_, &MqttOutput::on_connect_cb);
        mosquitto_disconnect_callback_set(mosq_, &MqttOutput::on_disconnect_cb);
        mosquitto_publish_callback_set(mosq_, &MqttOutput::on_publish_cb);
        mosquitto_log_callback_set(mosq_, &MqttOutput::on_log_cb);
        stop_requested_ = false;
        thread_ = std::thread([this] { run(); });
    }

    void stop() override {
        if (!thread_.joinable()) return;
        {
            std::lock_guard lock(mu_);
            stop_requested_ = true;
        }
        wake();
        thread_.join();
    }

    void publish(const SampleReport& r, double device_rate_hz) override {
        MqttDecimation& d = decimation_[r.device];
        if (d.device_rate != device_rate_hz) {
            d.device_rate = device_rate_hz;
            d.att = decimation(device_rate_hz, o_.rate_att_hz);
            d.bias = decimation(device_rate_hz, o_.rate_bias_hz);
            d.imu = decimation(device_rate_hz, o_.rate_imu_hz);
        }
        struct Want {
            unsigned n;
            double rate;
            std::int64_t* last;
            bool* sent;
            Stream s;
            const char* leaf;
        };
        for (const Want& w :
             {Want{d.att, o_.rate_att_hz, &d.last_att, &d.sent_att, Stream::attitude, "att"},
              Want{d.bias, o_.rate_bias_hz, &d.last_bias, &d.sent_bias, Stream::bias, "bias"},
              Want{d.imu, o_.rate_imu_hz, &d.last_imu, &d.sent_imu, Stream::corrected, "imu"}}) {
            if (w.n == 0) continue;
            if (device_rate_hz > 0) {
                if (r.seq % w.n != 0) continue;
            } else {
                const auto period = static_cast<std::int64_t>(1e9 / w.rate);
                if (*w.sent && r.t_ns - *w.last < period) continue;
                *w.sent = true;
                *w.last = r.t_ns;
            }
            if (!connected_.load(std::memory_order_relaxed)) {  // nothing to send it on
                dropped_.fetch_add(1, std::memory_order_relaxed);
                continue;
            }
            std::string payload = encode(r, w.s);
            if (!payload.empty() && payload.back() == '\n') payload.pop_back();
            push(MqttJob{false, r.device, w.leaf, std::move(payload)}, false);
        }
    }

    void device_event(const std::string& line) override {
        std::string l = line;
        while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.pop_back();
        push(MqttJob{true, {}, "", std::move(l)}, true);
    }

    std::map<std::string, std::uint64_t> stats() const override {
        return {{"published", published_.load()},     {"dropped", dropped_.load()},
                {"queue_full", queue_full_.load()},   {"connects", connects_.load()},
                {"disconnects", disconnects_.load()}, {"connected", connected_.load() ? 1u : 0u}};
    }

    std::string last_error() const override {
        std::lock_guard lock(err_mu_);
        return error_;
    }

private:
    void check(int rc, const std::string& what) {
        if (rc != MOSQ_ERR_SUCCESS) throw std::runtime_error(what + ": " + mosquitto_strerror(rc));
    }

    void wake() {
        std::uint64_t one = 1;
        [[maybe_unused]] ssize_t n = ::write(efd_, &one, sizeof one);
    }

    // Estimator thread (samples) or any thread (device events): a bounded queue, never waits
    // for the worker beyond the lock.
    void push(MqttJob&& job, bool is_device) {
        bool was_empty = false;
        {
            std::lock_guard lock(mu_);
            // Device events are rare and carry the retained state: they may exceed the cap
            // (by at most as much again), samples may not.
            std::size_t cap = is_device ? 2 * o_.queue_capacity : o_.queue_capacity;
            if (jobs_.size() >= cap) {
                queue_full_.fetch_add(1, std::memory_order_relaxed);
                dropped_.fetch_add(1, std::memory_order_relaxed);
                return;
            }
            was_empty = jobs_.empty();
            jobs_.push_back(std::move(job));
        }
        if (was_empty) wake();
    }

    std::string broker_text() const { return "broker " + host_port(o_.broker); }

    // Worker thread: the error for ?DEVICES, logged once until it changes or clears.
    void set_error(const std::string& msg) {
        {
            std::lock_guard lock(err_mu_);
            error_ = msg;
        }
        if (msg != logged_error_) {
            logged_error_ = msg;
            if (o_.log) o_.log("mqtt: " + msg);
        }
    }
    void clear_error() {
        {
            std::lock_guard lock(err_mu_);
            error_.clear();
        }
        if (o_.info)
            o_.info("mqtt: connected to " + broker_text() +
                    (logged_error_.empty() ? "" : " again"));
        logged_error_.clear();
    }

    static void on_connect_cb(mosquitto*, void* self, int rc) {
        static_cast<MqttOutput*>(self)->on_connect(rc);
    }
    static void on_disconnect_cb(mosquitto*, void* self, int rc) {
        static_cast<MqttOutput*>(self)->on_disconnect(rc);
    }
    static void on_publish_cb(mosquitto*, void* self, int /*mid*/) {
        auto* me = static_cast<MqttOutput*>(self);
        me->published_.fetch_add(1, std::memory_order_relaxed);
        if (me->inflight_ > 0) --me->inflight_;
    }

    // libmosquitto says why TLS failed only in its log ("OpenSSL Error[0]: error:0A000086:SSL
    // routines::certificate verify failed"): keep the reason for the error text.
    static void on_log_cb(mosquitto*, void* self, int level, const char* msg) {
        if (!(level & MOSQ_LOG_ERR) || !msg) return;
        std::string m = msg;
        if (m.find("OpenSSL Error") == std::string::npos) return;
        auto cut = m.rfind("::");
        static_cast<MqttOutput*>(self)->tls_reason_ =
            cut == std::string::npos ? m : m.substr(cut + 2);
    }

    std::string describe(int rc, int err) const {
        if (rc == MOSQ_ERR_ERRNO) return std::strerror(err);
        if (rc == MOSQ_ERR_EAI) return "cannot resolve " + o_.broker.host;
        if (rc == MOSQ_ERR_TLS && !tls_reason_.empty()) return "TLS: " + tls_reason_;
        return mosquitto_strerror(rc);
    }

    void on_connect(int rc) {
        if (rc == 0) {
            connected_ = true;
            connects_.fetch_add(1, std::memory_order_relaxed);
            backoff_s_ = o_.reconnect_min_s;
            inflight_ = 0;
            announce_ = true;
            clear_error();
        } else {
            refused_ = true;
            set_error(broker_text() + ": " + connack_text(mosquitto_connack_string(rc)));
        }
    }

    void on_disconnect(int rc) {
        socket_open_ = false;
        if (connected_) {
            connected_ = false;
            disconnects_.fetch_add(1, std::memory_order_relaxed);
            lost_connection_ = true;
            if (rc != 0 && !stopping_) set_error(broker_text() + ": connection lost");
        }
        inflight_ = 0;
        schedule_retry();
    }

    void schedule_retry() {
        next_try_ = MqttClock::now() + std::chrono::duration_cast<MqttClock::duration>(
                                           std::chrono::duration<double>(backoff_s_));
        backoff_s_ = std::min(backoff_s_ * 2, o_.reconnect_max_s);
    }

    // A loop function failed: the connection is gone (on_disconnect may have run already).
    void lost(int rc) {
        int err = errno;
        bool had_socket = socket_open_;
        if (mosquitto_socket(mosq_) >= 0) mosquitto_disconnect(mosq_);
        if (had_socket) on_disconnect(rc);
        // A connection that was up is "connection lost" (on_disconnect); a refusal has its
        // CONNACK text; anything else failed on the way (an asynchronous refusal, TLS).
        if (!refused_ && !lost_connection_) set_error(broker_text() + ": " + describe(rc, err));
    }

    void try_connect() {
        refused_ = false;
        lost_connection_ = false;
        tls_reason_.clear();
        errno = 0;
        int rc =
            mosquitto_connect_async(mosq_, o_.broker.host.c_str(), o_.broker.port, o_.keepalive_s);
        if (rc == MOSQ_ERR_SUCCESS) {
            socket_open_ = true;
            return;
        }
        const int err = errno;
        set_error(broker_text() + ": " + describe(rc, err));
        schedule_retry();
    }

    int send(const std::string& topic, const std::string& payload, bool retain) {
        ++inflight_;  // before: QoS 0 may complete (on_publish) inside mosquitto_publish
        int rc = mosquitto_publish(mosq_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                                   payload.data(), o_.qos, retain);
        if (rc != MOSQ_ERR_SUCCESS && inflight_ > 0) --inflight_;
        return rc;
    }

    std::string topic_id(const std::string& device) const {
        auto it = ids_.find(device);
        return it == ids_.end() ? device : it->second;
    }

    void publish_device(const MqttKnownDevice& d) {
        send(device_topic(o_.topic_prefix, d.ha.id, "device"), d.line, o_.retain_device);
        if (o_.homeassistant && discovered_.insert(d.ha.id).second)
            for (const auto& m : ha_discovery(d.ha, o_.topic_prefix, o_.discovery_prefix,
                                              o_.rate_att_hz > 0, o_.rate_bias_hz > 0))
                send(m.topic, m.payload, true);
    }

    void announce() {
        announce_ = false;
        discovered_.clear();
        send(status_topic(o_.topic_prefix), "online", true);
        for (const auto& [id, d] : known_) publish_device(d);
    }

    void handle(MqttJob& job) {
        if (job.is_device) {
            auto j = nlohmann::json::parse(job.payload, nullptr, false);
            if (!j.is_object() || !j.contains("path") || !j["path"].is_string()) return;
            std::string path = j["path"].get<std::string>();
            std::string id =
                j.contains("id") && j["id"].is_string() ? j["id"].get<std::string>() : path;
            ids_[path] = id;
            MqttKnownDevice& d = known_[id];
            d.line = job.payload;
            d.ha.id = id;
            d.ha.name = path;
            d.ha.model = j.contains("model") && j["model"].is_string()
                             ? j["model"].get<std::string>()
                             : (j.contains("driver") && j["driver"].is_string()
                                    ? j["driver"].get<std::string>()
                                    : std::string("IMU"));
            d.ha.sw_version = std::string(release());
            if (connected_) publish_device(d);
            return;
        }
        if (!connected_ || inflight_ >= o_.max_inflight ||
            send(device_topic(o_.topic_prefix, topic_id(job.device), job.leaf), job.payload,
                 false) != MOSQ_ERR_SUCCESS)
            dropped_.fetch_add(1, std::memory_order_relaxed);
    }

    void run() {
        next_try_ = MqttClock::now();
        backoff_s_ = o_.reconnect_min_s;
        std::deque<MqttJob> batch;
        for (;;) {
            bool pending;
            {
                std::lock_guard lock(mu_);
                if (stop_requested_) break;
                pending = !jobs_.empty();
            }
            auto now = MqttClock::now();
            if (!socket_open_ && now >= next_try_) try_connect();

            int timeout_ms = 1000;
            if (!socket_open_)
                timeout_ms = static_cast<int>(std::clamp<std::int64_t>(
                    std::chrono::duration_cast<std::chrono::milliseconds>(next_try_ - now).count() +
                        1,
                    0, 1000));
            if (pending) timeout_ms = 0;
            pollfd fds[2] = {{efd_, POLLIN, 0}, {-1, 0, 0}};
            int sock = socket_open_ ? mosquitto_socket(mosq_) : -1;
            if (sock >= 0) {
                fds[1].fd = sock;
                fds[1].events = POLLIN | (mosquitto_want_write(mosq_) ? POLLOUT : 0);
            }
            int n = ::poll(fds, 2, timeout_ms);
            if (n < 0 && errno != EINTR) break;
            if (fds[0].revents & POLLIN) {
                std::uint64_t v;
                [[maybe_unused]] ssize_t r = ::read(efd_, &v, sizeof v);
            }
            if (sock >= 0) {
                int rc = MOSQ_ERR_SUCCESS;
                if (fds[1].revents & (POLLIN | POLLERR | POLLHUP))
                    rc = mosquitto_loop_read(mosq_, 16);
                if (rc == MOSQ_ERR_SUCCESS && socket_open_ && mosquitto_want_write(mosq_))
                    rc = mosquitto_loop_write(mosq_, 16);
                if (rc == MOSQ_ERR_SUCCESS && socket_open_) rc = mosquitto_loop_misc(mosq_);
                if (rc != MOSQ_ERR_SUCCESS) lost(rc);
            }
            if (connected_ && announce_) announce();
            {
                std::lock_guard lock(mu_);
                batch.swap(jobs_);
            }
            for (auto& job : batch) handle(job);
            batch.clear();
        }
        shutdown();
    }

    // Says offline (the will is only for an unclean end), disconnects, flushes for up to 1 s.
    void shutdown() {
        stopping_ = true;
        if (!connected_) return;
        send(status_topic(o_.topic_prefix), "offline", true);
        mosquitto_disconnect(mosq_);
        auto end = MqttClock::now() + std::chrono::seconds(1);
        while (mosquitto_socket(mosq_) >= 0 && mosquitto_want_write(mosq_) &&
               MqttClock::now() < end) {
            pollfd p{mosquitto_socket(mosq_), POLLOUT, 0};
            if (::poll(&p, 1, 100) > 0 && mosquitto_loop_write(mosq_, 16) != MOSQ_ERR_SUCCESS)
                break;
        }
        connected_ = false;
    }

    const MqttOptions o_;
    mosquitto* mosq_ = nullptr;
    const int efd_;
    std::thread thread_;

    mutable std::mutex mu_;  // jobs_, stop_requested_
    std::deque<MqttJob> jobs_;
    bool stop_requested_ = false;

    mutable std::mutex err_mu_;
    std::string error_;

    std::atomic<bool> connected_{false};
    std::atomic<std::uint64_t> published_{0}, dropped_{0}, queue_full_{0}, connects_{0},
        disconnects_{0};

    // Estimator thread only.
    std::unordered_map<std::string, MqttDecimation> decimation_;

    // Worker thread only.
    bool socket_open_ = false, announce_ = false, refused_ = false, stopping_ = false;
    bool lost_connection_ = false;  // this connection was up and went away
    int inflight_ = 0;
    double backoff_s_ = 1;
    MqttClock::time_point next_try_;
    std::string logged_error_;
    std::string tls_reason_;  // from libmosquitto's log, for the last connection attempt
    std::unordered_map<std::string, std::string> ids_;  // device name → DEVICE id
    std::map<std::string, MqttKnownDevice> known_;      // by id
    std::set<std::string> discovered_;  // ids whose discovery was sent on this connection
};

}  // namespace

std::unique_ptr<Output> make_mqtt_output(MqttOptions o) {
    if (o.qos < 0 || o.qos > 1) throw std::invalid_argument("qos must be 0 or 1");
    return std::make_unique<MqttOutput>(std::move(o));
}

}  // namespace imud::ipc::mqtt
