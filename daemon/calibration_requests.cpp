#include "daemon/calibration_requests.hpp"

#include <time.h>

#include <cmath>
#include <stdexcept>

#include "daemon/calibration_collector.hpp"
#include "daemon/log.hpp"
#include "ipc/iso_time.hpp"
#include "ipc/messages.hpp"

namespace imud {
namespace {

using nlohmann::json;

struct CalibrationError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

constexpr std::size_t kMaxMagPerChunk = 2000;
constexpr double kMaxSeconds = 600;

std::string now_iso() {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return ipc::iso8601(static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec, 0, true);
}

json deg_json(const Eigen::Vector3d& v) {
    return json::array({v.x() * est::kRadToDeg, v.y() * est::kRadToDeg, v.z() * est::kRadToDeg});
}
json si_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

void allow_keys(const ipc::Request& r, std::initializer_list<const char*> keys) {
    for (auto it = r.args.begin(); it != r.args.end(); ++it) {
        bool ok = false;
        for (const char* k : keys) ok = ok || it.key() == k;
        if (!ok) throw CalibrationError("?" + r.name + ": unknown key \"" + it.key() + "\"");
    }
}

std::string device_arg(const ipc::Request& r) {
    const auto it = r.args.find("device");
    if (it == r.args.end() || !it->is_string() || it->get_ref<const std::string&>().empty())
        throw CalibrationError("?" + r.name + " needs \"device\" (a device name)");
    return it->get<std::string>();
}

std::string sensor_arg(const ipc::Request& r, bool required) {
    const auto it = r.args.find("sensor");
    if (it == r.args.end()) {
        if (required)
            throw CalibrationError("?" + r.name + " needs \"sensor\": gyro, accel or mag");
        return {};
    }
    const std::string s = it->is_string() ? it->get<std::string>() : std::string();
    if (s != "gyro" && s != "accel" && s != "mag")
        throw CalibrationError("?" + r.name +
                               ": \"sensor\" must be \"gyro\", \"accel\" or \"mag\"");
    return s;
}

double seconds_arg(const ipc::Request& r, double def) {
    const auto it = r.args.find("seconds");
    if (it == r.args.end()) return def;
    if (!it->is_number() || !(it->get<double>() >= 0.1 && it->get<double>() <= kMaxSeconds))
        throw CalibrationError("?" + r.name + ": \"seconds\" must be a number in [0.1, 600]");
    return it->get<double>();
}

// The gyro bias of a rest, or why the window was no rest (the thresholds of the device's
// rest detector: a spread beyond them is motion, a mean rate beyond bias_clip a turn).
GyroCalibration gyro_of(const CollectedSamples& c, const est::Params& p, const std::string& dev) {
    if (c.n < 10)
        throw CalibrationError("?CALIBRATE gyro: only " + std::to_string(c.n) + " samples from '" +
                               dev + "'; try more seconds");
    const double sg = c.gyr_std.norm(), sa = c.acc_std.norm();
    auto deg = [](double v) { return std::to_string(v * est::kRadToDeg); };
    if (sg > p.rest_th_gyr)
        throw CalibrationError("?CALIBRATE gyro: '" + dev + "' moved: gyro spread " + deg(sg) +
                               " deg/s > rest_th_gyr " + deg(p.rest_th_gyr) +
                               " deg/s; keep it still and try again");
    if (sa > p.rest_th_acc)
        throw CalibrationError("?CALIBRATE gyro: '" + dev + "' moved: accelerometer spread " +
                               std::to_string(sa) + " m/s² > rest_th_acc " +
                               std::to_string(p.rest_th_acc) + " m/s²; keep it still");
    if (c.gyr_mean.cwiseAbs().maxCoeff() > p.bias_clip)
        throw CalibrationError("?CALIBRATE gyro: '" + dev + "' turned: mean rate " +
                               deg(c.gyr_mean.cwiseAbs().maxCoeff()) + " deg/s > bias_clip " +
                               deg(p.bias_clip) + " deg/s");
    GyroCalibration g;
    g.bias = c.gyr_mean;
    g.sigma = c.gyr_std / std::sqrt(static_cast<double>(c.n));  // white noise: σ/√n
    g.seconds = c.seconds;
    g.time = now_iso();
    return g;
}

// Shown to clients: the stored object, gyro in deg/s.
json calibration_reply(const DeviceManager::CalibrationView& v) {
    json cal = calibration_to_json(v.stored);
    if (v.stored.gyro) {
        cal["gyro"]["bias"] = deg_json(v.stored.gyro->bias);
        cal["gyro"]["sigma"] = deg_json(v.stored.gyro->sigma);
    }
    return {{"class", "CALIBRATION"},
            {"device", v.device},
            {"stable_id", v.stable_id},
            {"mag_overridden", v.mag_from_conf},
            {"calibration", cal}};
}

}  // namespace

CalibrationRequests::CalibrationRequests(DeviceManager& devices) : devices_(devices) {}

CalibrationRequests::~CalibrationRequests() { stop(); }

void CalibrationRequests::stop() {
    {
        std::lock_guard lock(mu_);
        for (const auto& w : active_)
            if (auto c = w.lock()) c->cancel();
    }
    worker_.stop();
}

bool CalibrationRequests::handle_later(const ipc::Request& r, const ipc::Reply& reply) {
    if (r.name != "CALIBRATE" && r.name != "CALIBRATION") return false;
    // Showing only reads the table: answered at once, not behind another client's collection.
    if (r.name == "CALIBRATION" && !r.args.contains("reset") && !r.args.contains("accel") &&
        !r.args.contains("mag")) {
        try {
            reply(calibration(r));
        } catch (const std::exception& e) {
            reply({ipc::encode_error(e.what())});
        }
        return true;
    }
    auto job = [this, r, reply] {
        try {
            reply(r.name == "CALIBRATE" ? calibrate(r) : calibration(r));
        } catch (const std::exception& e) {
            reply({ipc::encode_error(e.what())});
        }
    };
    if (!worker_.post(std::move(job)))
        reply({ipc::encode_error("?" + r.name +
                                 ": imud is stopping, or too many calibration "
                                 "requests are queued; try again")});
    return true;
}

CollectedSamples CalibrationRequests::collect(const std::string& device, double seconds,
                                              std::size_t max_mag) {
    auto c = std::make_shared<CalibrationCollector>(seconds, max_mag);
    {
        std::lock_guard lock(mu_);
        std::erase_if(active_, [](const auto& w) { return w.expired(); });
        active_.push_back(c);
    }
    devices_.collect(device, c);
    // The device's own clock decides when the span is over; a silent device ends it here.
    const auto limit = std::chrono::milliseconds(static_cast<long>(seconds * 1000) + 3000);
    if (!c->wait(limit)) {
        if (c->cancelled())
            throw CalibrationError("?CALIBRATE: cancelled: imud is stopping, or '" + device +
                                   "' was removed");
        c->cancel();
        if (c->result().n == 0 && c->result().mag.empty())
            throw CalibrationError("?CALIBRATE: no samples from '" + device + "'");
        throw CalibrationError("?CALIBRATE: '" + device + "' stopped sending, or imud is stopping");
    }
    return c->result();
}

std::vector<std::string> CalibrationRequests::calibrate(const ipc::Request& r) {
    allow_keys(r, {"device", "sensor", "seconds"});
    const std::string dev = device_arg(r);
    const std::string sensor = sensor_arg(r, true);
    const double seconds = seconds_arg(r, sensor == "gyro" ? 5.0 : 1.0);
    const auto view = devices_.calibration(dev);  // unknown device: refused before collecting
    const CollectedSamples c = collect(dev, seconds, sensor == "mag" ? kMaxMagPerChunk : 0);
    json out = {{"class", "CALIBRATE"},
                {"device", view.device},
                {"sensor", sensor},
                {"seconds", c.seconds},
                {"samples", c.n}};
    if (sensor == "gyro") {
        DeviceCalibration cal = devices_.calibration(dev).stored;
        cal.gyro = gyro_of(c, view.params, dev);
        devices_.set_calibration(dev, cal, /*new_gyro=*/true);
        log::info(view.device + ": gyro calibrated, bias stored");
        out["bias"] = deg_json(cal.gyro->bias);
        out["sigma"] = deg_json(cal.gyro->sigma);
        out["stored"] = true;
    } else {
        const bool still = c.n > 1 && c.gyr_std.norm() <= view.params.rest_th_gyr &&
                           c.acc_std.norm() <= view.params.rest_th_acc;
        out["acc_mean"] = si_json(c.acc_mean);
        out["acc_std"] = si_json(c.acc_std);
        out["gyro_mean"] = deg_json(c.gyr_mean);
        out["gyro_std"] = deg_json(c.gyr_std);
        out["still"] = still;
        if (sensor == "mag") {
            json pts = json::array();
            for (const auto& m : c.mag) pts.push_back(si_json(m));
            out["mag"] = pts;
        }
    }
    return {ipc::json_line(out)};
}

std::vector<std::string> CalibrationRequests::calibration(const ipc::Request& r) {
    allow_keys(r, {"device", "reset", "sensor", "accel", "mag"});
    const std::string dev = device_arg(r);
    auto view = devices_.calibration(dev);
    const auto reset = r.args.find("reset");
    if (reset != r.args.end() && !reset->is_boolean())
        throw CalibrationError("?CALIBRATION: \"reset\" must be true or false");
    const bool resetting = reset != r.args.end() && reset->get<bool>();
    const std::string sensor = sensor_arg(r, false);
    if (!sensor.empty() && !resetting)
        throw CalibrationError("?CALIBRATION: \"sensor\" goes with \"reset\"");
    if (resetting && (r.args.contains("accel") || r.args.contains("mag")))
        throw CalibrationError(
            "?CALIBRATION: \"reset\" and a calibration to store exclude each other");
    DeviceCalibration cal = view.stored;
    bool changed = false;
    if (resetting) {
        if (sensor.empty() || sensor == "gyro") cal.gyro.reset();
        if (sensor.empty() || sensor == "accel") cal.accel.reset();
        if (sensor.empty() || sensor == "mag") cal.mag.reset();
        changed = true;
    }
    try {
        if (r.args.contains("accel")) {
            cal.accel = accel_record_from_json(r.args["accel"]);
            cal.accel->time = now_iso();
            changed = true;
        }
        if (r.args.contains("mag")) {
            cal.mag = mag_record_from_json(r.args["mag"]);
            cal.mag->time = now_iso();
            changed = true;
        }
    } catch (const std::invalid_argument& e) {
        throw CalibrationError(std::string("?CALIBRATION: ") + e.what());
    }
    if (changed) {
        devices_.set_calibration(dev, cal, /*new_gyro=*/false);
        log::info(view.device + (resetting ? ": calibration reset" : ": calibration stored"));
        view = devices_.calibration(dev);
    }
    return {ipc::json_line(calibration_reply(view))};
}

}  // namespace imud
