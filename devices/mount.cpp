// Mount rotations: presets, the "r11,...,r33" form, and the rotation check (to 1e-3, so a
// matrix written with three decimals, 0.707, still passes).
#include "devices/mount.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include "devices/format_number.hpp"
#include "devices/text.hpp"

namespace imud {
namespace {

constexpr double kRotationTol = 1e-3;

// Rotation by 90°·k about axis a (0 = x, 1 = y, 2 = z), right-hand rule.
constexpr Mat3 quarter_turn(int a, int k) {
    constexpr int cos_k[] = {1, 0, -1, 0};
    constexpr int sin_k[] = {0, 1, 0, -1};
    const double c = cos_k[k % 4], s = sin_k[k % 4];
    const int i = (a + 1) % 3, j = (a + 2) % 3;  // the plane turned: (y,z), (z,x), (x,y)
    Mat3 m{};
    m[a][a] = 1;
    m[i][i] = c;
    m[i][j] = 0.0 - s;  // +0, not -0: "-0" would read oddly in messages
    m[j][i] = s;
    m[j][j] = c;
    return m;
}

// Sensor-to-body columns: where the sensor's x, y, z point (body x right, y forward, z up).
constexpr MountPreset kPresets[] = {
    {"identity", kIdentityMat3, "sensor x right, y forward, z up (the body frame itself)"},
    {"x-forward-z-up",
     {{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}},
     "sensor x forward, y left, z up (ROS's FLU; the same as rot-z-90)"},
    {"x-forward-z-down",
     {{{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}},
     "sensor x forward, y right, z down (aviation's FRD)"},
    {"upside-down",
     {{{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}}},
     "sensor x left, y forward, z down (the board flipped about its forward axis)"},
    {"rot-x-90", quarter_turn(0, 1), "sensor turned 90° about body x (right-hand rule)"},
    {"rot-x-180", quarter_turn(0, 2), "sensor turned 180° about body x"},
    {"rot-x-270", quarter_turn(0, 3), "sensor turned 270° (-90°) about body x"},
    {"rot-y-90", quarter_turn(1, 1), "sensor turned 90° about body y"},
    {"rot-y-180", quarter_turn(1, 2), "sensor turned 180° about body y (= upside-down)"},
    {"rot-y-270", quarter_turn(1, 3), "sensor turned 270° (-90°) about body y"},
    {"rot-z-90", quarter_turn(2, 1),
     "sensor turned 90° counter-clockwise seen from above: heading + 90°"},
    {"rot-z-180", quarter_turn(2, 2), "sensor turned 180° about body z: heading + 180°"},
    {"rot-z-270", quarter_turn(2, 3), "sensor turned 90° clockwise seen from above: heading - 90°"},
};

double dot_rows(const Mat3& m, int a, int b) {
    return m[a][0] * m[b][0] + m[a][1] * m[b][1] + m[a][2] * m[b][2];
}

double determinant(const Mat3& m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

std::string preset_names() {
    return join(mount_presets(), ", ", [](const MountPreset& p) { return p.name; });
}

// Nine comma-separated numbers, row-major.
Mat3 parse_numbers(std::string_view text) {
    std::vector<std::string> items;
    std::size_t pos = 0;
    while (true) {
        const auto comma = text.find(',', pos);
        items.emplace_back(
            trim_blanks(text.substr(pos, comma == std::string_view::npos ? comma : comma - pos)));
        if (comma == std::string_view::npos) break;
        pos = comma + 1;
    }
    if (items.size() != 9)
        throw MountError("'" + std::string(text) + "': expected 9 numbers r11,...,r33 (got " +
                         std::to_string(items.size()) + ") or a preset (" + preset_names() + ")");
    Mat3 m{};
    for (std::size_t k = 0; k < 9; ++k) {
        const std::string& s = items[k];
        double v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
            throw MountError("'" + std::string(text) + "': item " + std::to_string(k + 1) + " '" +
                             s + "' is not a finite number");
        m[k / 3][k % 3] = v;
    }
    return m;
}

}  // namespace

std::span<const MountPreset> mount_presets() { return kPresets; }

std::optional<std::string> rotation_problem(const Mat3& m) {
    for (const auto& row : m)
        for (double v : row)
            if (!std::isfinite(v)) return "an element is not finite";
    for (int i = 0; i < 3; ++i) {
        const double len = std::sqrt(dot_rows(m, i, i));
        if (std::abs(len - 1) > kRotationTol)
            return "row " + std::to_string(i + 1) + " has length " + format_number(len) + ", not 1";
    }
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (std::abs(dot_rows(m, i, j)) > kRotationTol)
                return "rows " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                       " are not orthogonal (dot product " + format_number(dot_rows(m, i, j)) + ")";
    const double det = determinant(m);
    if (std::abs(det - 1) > kRotationTol)
        return "determinant " + format_number(det) + (det < 0 ? " (a reflection)" : "") +
               ", not +1";
    return std::nullopt;
}

std::string mat3_text(const Mat3& m) {
    std::string out = "[";
    for (int i = 0; i < 3; ++i) {
        out += i ? ",[" : "[";
        for (int j = 0; j < 3; ++j) out += (j ? "," : "") + format_number(m[i][j]);
        out += "]";
    }
    return out + "]";
}

Mat3 checked_rotation(const Mat3& m) {
    if (auto why = rotation_problem(m))
        throw MountError(mat3_text(m) +
                         " is not a rotation (orthonormal with determinant +1, to 1e-3): " + *why);
    return m;
}

Mat3 parse_mount(std::string_view text) {
    const std::string name(trim_blanks(text));
    for (const MountPreset& p : kPresets)
        if (name == p.name) return p.m;
    // A word where numbers belong is a mistyped preset, not a count error.
    if (name.find(',') == std::string::npos)
        throw MountError("'" + name + "': unknown preset (known: " + preset_names() +
                         ") and not 9 numbers r11,...,r33");
    return checked_rotation(parse_numbers(text));
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
    Mat3 out{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    return out;
}

Vec3d rotate(const Mat3& m, const Vec3d& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

bool is_identity(const Mat3& m) { return m == kIdentityMat3; }

Mount Mount::of(const std::optional<Mat3>& mount, const std::optional<Mat3>& mag_mount) {
    Mount out;
    if (mount) out.imu = out.mag = *mount;
    if (mag_mount) out.mag = *mag_mount;
    return out;
}

Sample Mount::apply(const Sample& s) const {
    Sample out = s;
    out.acc = rotate(imu, s.acc);
    out.gyr = rotate(imu, s.gyr);
    out.mag = rotate(mag, s.mag);
    return out;
}

}  // namespace imud
