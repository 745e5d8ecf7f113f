#include "estimator/accel_calibration.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace imud::est {
namespace {

// Unknowns: offset (3), the correction's diagonal (3), and with cross-axis its upper triangle
// (3). An upper-triangular correction fixes the frame: any rotation of a full matrix fits the
// poses equally well, so only 6 of its 9 entries are observable.
constexpr int kDiagParams = 6;
constexpr int kCrossParams = 9;
constexpr double kAccelMinInverseCondition = 1e-4;
constexpr int kAccelFitIterations = 50;

struct AccelFit {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    Eigen::Matrix3d t = Eigen::Matrix3d::Identity();  // the correction K⁻¹
};

void accel_apply_step(AccelFit& f, const Eigen::VectorXd& dx, int params) {
    f.offset += dx.head<3>();
    for (int i = 0; i < 3; ++i) f.t(i, i) += dx(3 + i);
    if (params == kCrossParams) {
        f.t(0, 1) += dx(6);
        f.t(0, 2) += dx(7);
        f.t(1, 2) += dx(8);
    }
}

// Residuals |T (a − o)| − g and their Jacobian with respect to the unknowns.
void accel_linearize(const AccelFit& f, const std::vector<Eigen::Vector3d>& poses, double g,
                     int params, Eigen::VectorXd& r, Eigen::MatrixXd& j) {
    const auto n = static_cast<Eigen::Index>(poses.size());
    r.resize(n);
    j.resize(n, params);
    for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Vector3d d = poses[static_cast<std::size_t>(i)] - f.offset;
        const Eigen::Vector3d c = f.t * d;
        const double norm = c.norm();
        const Eigen::Vector3d u = norm > 0 ? Eigen::Vector3d(c / norm) : Eigen::Vector3d::Zero();
        r(i) = norm - g;
        j.block<1, 3>(i, 0) = -(u.transpose() * f.t);
        for (int k = 0; k < 3; ++k) j(i, 3 + k) = u(k) * d(k);
        if (params == kCrossParams) {
            j(i, 6) = u(0) * d(1);
            j(i, 7) = u(0) * d(2);
            j(i, 8) = u(1) * d(2);
        }
    }
}

double accel_rms(const Eigen::VectorXd& r) {
    return r.size() > 0 ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0;
}

// Gauss-Newton from the identity; nullopt when the Jacobian is (near) singular: the poses do
// not determine these unknowns. `cond` receives the Jacobian's condition number.
std::optional<AccelFit> accel_gauss_newton(const std::vector<Eigen::Vector3d>& poses, double g,
                                           int params, double* cond) {
    AccelFit f;
    Eigen::VectorXd r;
    Eigen::MatrixXd j;
    for (int it = 0; it < kAccelFitIterations; ++it) {
        accel_linearize(f, poses, g, params, r, j);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const auto& s = svd.singularValues();
        *cond =
            s(s.size() - 1) > 0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
        if (!(s(s.size() - 1) > kAccelMinInverseCondition * s(0))) return std::nullopt;
        const Eigen::VectorXd dx = svd.solve(-r);
        accel_apply_step(f, dx, params);
        if (!f.t.allFinite() || !f.offset.allFinite()) return std::nullopt;
        if (dx.norm() < 1e-12) break;
    }
    return f;
}

std::optional<AccelCalibration> accel_refuse(std::string* why, const std::string& msg) {
    if (why != nullptr) *why = msg;
    return std::nullopt;
}

}  // namespace

std::optional<AccelCalibration> fit_accel_calibration(const std::vector<Eigen::Vector3d>& poses,
                                                      double g, bool try_cross, std::string* why) {
    if (poses.size() < kMinAccelPoses)
        return accel_refuse(why, "need at least " + std::to_string(kMinAccelPoses) +
                                     " poses, got " + std::to_string(poses.size()));
    for (const auto& p : poses)
        if (!p.allFinite()) return accel_refuse(why, "a pose is NaN or infinite");
    if (!(g > 0)) return accel_refuse(why, "gravity must be > 0");

    double cond = 0;
    std::optional<AccelFit> fit;
    bool cross = false;
    // Cross-axis needs more poses than unknowns, or it fits the noise exactly.
    if (try_cross && poses.size() > static_cast<std::size_t>(kCrossParams)) {
        fit = accel_gauss_newton(poses, g, kCrossParams, &cond);
        cross = fit.has_value();
    }
    if (!fit) fit = accel_gauss_newton(poses, g, kDiagParams, &cond);
    if (!fit)
        return accel_refuse(why,
                            "the poses do not determine offset and scale of every axis (each axis "
                            "must point up and down once; condition number " +
                                std::to_string(cond) + ")");

    AccelCalibration c;
    c.offset = fit->offset;
    c.correction = fit->t;
    c.sensitivity = fit->t.inverse();
    c.cross_axis = cross;
    c.condition = cond;
    Eigen::VectorXd before(static_cast<Eigen::Index>(poses.size()));
    Eigen::VectorXd after(before.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
        before(static_cast<Eigen::Index>(i)) = poses[i].norm() - g;
        after(static_cast<Eigen::Index>(i)) = apply_accel_calibration(c, poses[i]).norm() - g;
    }
    c.error_before = accel_rms(before);
    c.residual = accel_rms(after);
    for (int i = 0; i < 3; ++i) {
        const double s = c.sensitivity(i, i);
        if (!(s > 0.5 && s < 2) || !(std::fabs(c.offset(i)) < 0.5 * g))
            return accel_refuse(why, "implausible result (scale " + std::to_string(s) +
                                         ", offset " + std::to_string(c.offset(i)) +
                                         " m/s² on axis " +
                                         std::string(1, static_cast<char>('x' + i)) + ")");
    }
    return c;
}

Eigen::Vector3d apply_accel_calibration(const AccelCalibration& c, const Eigen::Vector3d& raw) {
    return c.correction * (raw - c.offset);
}

}  // namespace imud::est
