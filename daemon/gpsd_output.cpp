#include "daemon/gpsd_output.hpp"

#include <time.h>
#include <unistd.h>

#include "ipc/tcp_listen.hpp"

namespace imud {
namespace {

std::int64_t realtime_now_ns() {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return ts.tv_sec * 1'000'000'000LL + ts.tv_nsec;
}

// Counters shown in ?DEVICES' outputs: the ones a user of the port asks about.
constexpr const char* kShownStats[] = {"clients", "watching",     "accepted", "lines_sent",
                                       "dropped", "bad_requests", "denied",   "rejected_full"};

}  // namespace

std::vector<std::string> GpsdHandler::handle(const ipc::Request& r, const ipc::Peer&) {
    ipc::gpsd::GpsdDialect says(0);
    if (r.name == "DEVICES") return {devices_line()};
    if (r.name == "POLL") return {poll_line()};
    return {says.error("?" + r.name + " is not supported by imud's gpsd listener")};
}

std::optional<double> GpsdHandler::device_rate(const std::string& device) {
    return devices_.rate(device);
}

// gpsd's DEVICES: path is imud's device name (what WATCH's "device" takes).
std::string GpsdHandler::devices_line() {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const DeviceView& v : devices_.list()) {
        nlohmann::ordered_json d;
        d["class"] = "DEVICE";
        d["path"] = v.name;
        d["driver"] = "imud " + v.info.driver;
        if (!v.info.model.empty()) d["subtype"] = v.info.model;
        list.push_back(std::move(d));
    }
    nlohmann::ordered_json j;
    j["class"] = "DEVICES";
    j["devices"] = std::move(list);
    return ipc::gpsd::gpsd_line(j);
}

// gpsd's POLL: no fixes (tpv, sky empty); the latest ATT of every device in "att".
std::string GpsdHandler::poll_line() {
    const std::int64_t now = realtime_now_ns();
    nlohmann::ordered_json att = nlohmann::ordered_json::array();
    for (const ipc::SampleReport& r : devices_.latest(""))
        att.push_back(ipc::gpsd::att_object(r));  // each at its sample's own time
    nlohmann::ordered_json j;
    j["class"] = "POLL";
    j["time"] = ipc::gpsd::iso8601_utc(now);
    j["active"] = devices_.list().size();
    j["tpv"] = nlohmann::ordered_json::array();
    j["sky"] = nlohmann::ordered_json::array();
    j["att"] = std::move(att);
    return ipc::gpsd::gpsd_line(j);
}

GpsdOutput::GpsdOutput(std::string listen, double rate, std::size_t max_clients,
                       DeviceManager& devices, std::function<void(const std::string&)> log)
    : listen_(std::move(listen)),
      max_clients_(max_clients),
      log_(std::move(log)),
      dialect_(rate),
      handler_(devices) {}

GpsdOutput::~GpsdOutput() { stop(); }

void GpsdOutput::start() {
    const int fd = ipc::listen_tcp(listen_);
    ipc::ServerOptions so;
    so.path = "gpsd listener " + listen_;
    so.listen_fd = fd;
    so.dialect = &dialect_;
    so.read_only = true;
    so.max_clients = max_clients_;
    so.max_clients_per_uid = 0;  // every TCP peer looks like the same unknown user
    so.log = log_;
    try {
        server_ = std::make_unique<ipc::Server>(so, handler_);
    } catch (...) {
        close(fd);
        throw;
    }
    server_->start();
}

void GpsdOutput::stop() {
    if (server_) server_->stop();
}

void GpsdOutput::publish(const ipc::SampleReport& r, double device_rate_hz) {
    if (server_) server_->publish(r, device_rate_hz);
}

std::map<std::string, std::uint64_t> GpsdOutput::stats() const {
    std::map<std::string, std::uint64_t> out;
    if (!server_) return out;
    const auto all = server_->stats();
    for (const char* key : kShownStats)
        if (auto it = all.find(key); it != all.end()) out[key] = it->second;
    return out;
}

}  // namespace imud
