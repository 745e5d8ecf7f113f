#include "daemon/calibration_store.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "daemon/calibration_collector.hpp"
#include "daemon/state_store.hpp"

namespace imud {
namespace {

using nlohmann::json;

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json mat_json(const Eigen::Matrix3d& m) {
    json rows = json::array();
    for (int i = 0; i < 3; ++i) rows.push_back(json::array({m(i, 0), m(i, 1), m(i, 2)}));
    return rows;
}

[[noreturn]] void bad_field(const std::string& what) {
    throw std::invalid_argument("calibration: " + what);
}

Eigen::Vector3d vec_field(const json& j, const char* key) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_array() || it->size() != 3)
        bad_field(std::string(key) + ": expected [x,y,z]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
        if (!(*it)[i].is_number()) bad_field(std::string(key) + ": expected numbers");
        v(i) = (*it)[i].get<double>();
    }
    if (!v.allFinite()) bad_field(std::string(key) + ": not finite");
    return v;
}

Eigen::Matrix3d mat_field(const json& j, const char* key) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_array() || it->size() != 3)
        bad_field(std::string(key) + ": expected a 3x3 matrix");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
        const json& row = (*it)[r];
        if (!row.is_array() || row.size() != 3)
            bad_field(std::string(key) + ": expected a 3x3 matrix");
        for (int c = 0; c < 3; ++c) {
            if (!row[c].is_number()) bad_field(std::string(key) + ": expected numbers");
            m(r, c) = row[c].get<double>();
        }
    }
    if (!m.allFinite()) bad_field(std::string(key) + ": not finite");
    return m;
}

double num_field(const json& j, const char* key, double def) {
    const auto it = j.find(key);
    if (it == j.end()) return def;
    if (!it->is_number() || !std::isfinite(it->get<double>()))
        bad_field(std::string(key) + ": expected a number");
    return it->get<double>();
}

std::string time_field(const json& j) {
    const auto it = j.find("time");
    if (it == j.end()) return {};
    if (!it->is_string()) bad_field("time: expected a string");
    return it->get<std::string>();
}

void need_object(const json& j, const char* what) {
    if (!j.is_object()) bad_field(std::string(what) + ": expected an object");
}

GyroCalibration gyro_from_json(const json& j) {
    need_object(j, "gyro");
    GyroCalibration g;
    g.bias = vec_field(j, "bias");
    g.sigma = vec_field(j, "sigma");
    g.seconds = num_field(j, "seconds", 0);
    g.time = time_field(j);
    if ((g.sigma.array() < 0).any()) bad_field("gyro sigma: must be >= 0");
    return g;
}

Eigen::Matrix3d rotation_of(const Mat3& m) {
    Eigen::Matrix3d r;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) r(i, k) = m[i][k];
    return r;
}

}  // namespace

AccelCalibrationRecord accel_record_from_json(const json& j) {
    need_object(j, "accel");
    AccelCalibrationRecord a;
    a.fit.offset = vec_field(j, "offset");
    const Eigen::Vector3d scale = vec_field(j, "scale");
    Eigen::Matrix3d k = scale.asDiagonal();
    if (j.contains("cross")) {
        const Eigen::Matrix3d cross = mat_field(j, "cross");
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                if (r != c) k(r, c) = cross(r, c);
        a.fit.cross_axis = true;
    }
    for (int i = 0; i < 3; ++i)
        if (!(scale(i) > 0.5 && scale(i) < 2)) bad_field("accel scale: must be in (0.5, 2)");
    if (!(std::fabs(k.determinant()) > 0.1)) bad_field("accel: sensitivity matrix is singular");
    a.fit.sensitivity = k;
    a.fit.correction = k.inverse();
    a.fit.residual = num_field(j, "residual", 0);
    a.fit.error_before = num_field(j, "error_before", 0);
    a.time = time_field(j);
    return a;
}

MagCalibrationRecord mag_record_from_json(const json& j) {
    need_object(j, "mag");
    MagCalibrationRecord m;
    m.fit.offset = vec_field(j, "hard_iron");
    m.fit.soft_iron = mat_field(j, "soft_iron");
    if (!(std::fabs(m.fit.soft_iron.determinant()) > 1e-6)) bad_field("mag soft_iron: singular");
    m.fit.residual_ut = num_field(j, "residual", 0);
    m.fit.field_ut = num_field(j, "field_ut", 0);
    m.time = time_field(j);
    return m;
}

json calibration_to_json(const DeviceCalibration& c) {
    json j = {{"version", kCalibrationVersion}};
    if (c.gyro)
        j["gyro"] = {{"bias", vec_json(c.gyro->bias)},
                     {"sigma", vec_json(c.gyro->sigma)},
                     {"seconds", c.gyro->seconds},
                     {"time", c.gyro->time}};
    if (c.accel) {
        const auto& f = c.accel->fit;
        j["accel"] = {{"offset", vec_json(f.offset)},
                      {"scale", vec_json(f.sensitivity.diagonal())},
                      {"residual", f.residual},
                      {"error_before", f.error_before},
                      {"time", c.accel->time}};
        if (f.cross_axis) {
            Eigen::Matrix3d cross = f.sensitivity;
            cross.diagonal().setZero();
            j["accel"]["cross"] = mat_json(cross);
        }
    }
    if (c.mag)
        j["mag"] = {{"hard_iron", vec_json(c.mag->fit.offset)},
                    {"soft_iron", mat_json(c.mag->fit.soft_iron)},
                    {"residual", c.mag->fit.residual_ut},
                    {"field_ut", c.mag->fit.field_ut},
                    {"time", c.mag->time}};
    return j;
}

DeviceCalibration calibration_from_json(const json& j) {
    need_object(j, "calibration");
    if (j.value("version", json()) != json(kCalibrationVersion))
        bad_field("unsupported version " + j.value("version", json()).dump());
    DeviceCalibration c;
    if (j.contains("gyro")) c.gyro = gyro_from_json(j["gyro"]);
    if (j.contains("accel")) c.accel = accel_record_from_json(j["accel"]);
    if (j.contains("mag")) c.mag = mag_record_from_json(j["mag"]);
    return c;
}

Sample SlotCalibration::apply(const Sample& raw) const {
    if (!stored.accel || !raw.has(kHasAcc)) return raw;
    Sample s = raw;
    const Eigen::Vector3d a =
        est::apply_accel_calibration(stored.accel->fit, {raw.acc[0], raw.acc[1], raw.acc[2]});
    s.acc = {a.x(), a.y(), a.z()};
    return s;
}

void SlotCalibration::observe(const Sample& raw) {
    if (collectors.empty()) return;
    for (const auto& c : collectors) c->observe(raw);
    std::erase_if(collectors, [](const auto& c) { return c->finished(); });
}

void SlotCalibration::cancel_collections() {
    for (const auto& c : collectors) c->cancel();
    collectors.clear();
}

bool conf_sets_mag(const std::vector<const std::map<std::string, std::string>*>& settings) {
    for (const auto* m : settings)
        for (const auto& kv : *m)
            if (kv.first.rfind("mag_hard_", 0) == 0 || kv.first.rfind("mag_soft_", 0) == 0)
                return true;
    return false;
}

// Sensor frame: m_cal = S (m_s − h). With m_b = R m_s: m_cal_b = R S Rᵀ (m_b − R h).
void apply_mag_params(const SlotCalibration& c, const Mount& m, est::Params& p) {
    if (c.mag_from_conf) return;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
    if (c.stored.mag) {
        const Eigen::Matrix3d r = rotation_of(m.mag);
        h = r * c.stored.mag->fit.offset;
        s = r * c.stored.mag->fit.soft_iron * r.transpose();
    }
    p.mag_hard_x = h.x();
    p.mag_hard_y = h.y();
    p.mag_hard_z = h.z();
    double* rows[3][3] = {{&p.mag_soft_xx, &p.mag_soft_xy, &p.mag_soft_xz},
                          {&p.mag_soft_yx, &p.mag_soft_yy, &p.mag_soft_yz},
                          {&p.mag_soft_zx, &p.mag_soft_zy, &p.mag_soft_zz}};
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) *rows[i][k] = s(i, k);
}

void apply_gyro_prior(const SlotCalibration& c, const Mount& m, est::Estimator& e) {
    if (!c.stored.gyro) return;
    const Eigen::Matrix3d r = rotation_of(m.imu);
    const Eigen::Vector3d b = r * c.stored.gyro->bias;
    const Eigen::Matrix3d cov =
        r * Eigen::Vector3d(c.stored.gyro->sigma.array().square()).asDiagonal() * r.transpose();
    est::State st = e.state();
    for (int i = 0; i < 3; ++i) {
        st.hybrid.bias.b[static_cast<std::size_t>(i)] = b(i);
        for (int k = 0; k < 3; ++k)
            st.hybrid.bias.p[static_cast<std::size_t>(3 * i + k)] = cov(i, k);
    }
    st.hybrid.bias_before_rest = st.hybrid.bias;
    e.set_state(st);
}

void restore_calibration(StateStore& store, const std::string& stable_id, const Mount& m,
                         bool gyro_prior, SlotCalibration& c, est::Params& p, est::Estimator& e,
                         std::string& warning) {
    const json j = store.load_calibration(stable_id);
    if (j.is_null()) return;
    try {
        c.stored = calibration_from_json(j);
    } catch (const std::invalid_argument& err) {
        if (warning.empty()) warning = store.path_for(stable_id) + ": " + err.what() + "; ignored";
        return;
    }
    if (c.stored.mag) {
        apply_mag_params(c, m, p);
        e.set_params(p);
    }
    if (gyro_prior) apply_gyro_prior(c, m, e);
}

}  // namespace imud
