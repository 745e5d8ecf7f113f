// The mount rotation: how a sensor sits in the body (vehicle) frame, applied to every sample
// before the estimator. Pure: parsing, presets, validation, composition, application.
//
// Body frame (the estimator's, docs/estimator.md): x right, y forward, z up; the heading is the
// direction of +y. A mount M is row-major and maps sensor axes into it: v_body = M · v_sensor,
// so column j of M is where sensor axis j points in the body frame.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "devices/sample.hpp"

namespace imud {

using Mat3 = std::array<std::array<double, 3>, 3>;  ///< row-major
inline constexpr Mat3 kIdentityMat3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

/// A mount that cannot be parsed or is not a rotation; what() names the text or matrix.
class MountError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// A named mount ("rot-z-90"), for the presets table of imud.conf(5).
struct MountPreset {
    const char* name;
    Mat3 m;
    const char* doc;  ///< one line: where the sensor's axes point
};
std::span<const MountPreset> mount_presets();

/// How far M is from a rotation: nullopt when orthonormal with det +1 (each to 1e-3),
/// else the reason ("row 1 has length 2", "det -1: a reflection", "not finite").
std::optional<std::string> rotation_problem(const Mat3& m);

/// "[[0,-1,0],[1,0,0],[0,0,1]]": the matrix as imud.conf writes it, for messages and DEVICES.
std::string mat3_text(const Mat3& m);

/// M itself when it is a rotation; throws MountError "[[..]] is not a rotation (...): why".
Mat3 checked_rotation(const Mat3& m);

/// A preset name or nine comma-separated numbers r11,r12,...,r33 (row-major), checked to be
/// a rotation. Throws MountError.
Mat3 parse_mount(std::string_view text);

Mat3 multiply(const Mat3& a, const Mat3& b);  ///< a · b
Vec3d rotate(const Mat3& m, const Vec3d& v);  ///< m · v
bool is_identity(const Mat3& m);              ///< exactly the identity

/// A device's mount: `imu` for acc and gyro, `mag` for the magnetometer (the same unless a
/// separate mag_mount was given: boards whose magnetometer axes differ).
struct Mount {
    Mat3 imu = kIdentityMat3;
    Mat3 mag = kIdentityMat3;

    /// From `mount` and `mag_mount` (either may be absent: identity, and mag follows imu).
    static Mount of(const std::optional<Mat3>& mount, const std::optional<Mat3>& mag_mount);
    bool identity() const { return is_identity(imu) && is_identity(mag); }
    /// The sample's acc, gyr and mag rotated into the body frame (other fields as they are).
    Sample apply(const Sample& s) const;
};

}  // namespace imud
