// One IMU reading as every backend delivers it: SI units, CLOCK_MONOTONIC time.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace imud {

using Vec3d = std::array<double, 3>;

/// Which fields of a Sample hold a fresh reading (magnetometers often run slower).
enum SampleField : std::uint8_t {
    kHasGyr = 1u << 0,
    kHasAcc = 1u << 1,
    kHasMag = 1u << 2,
    kHasTemp = 1u << 3,
    kHasDevQuat = 1u << 4,  ///< dev_quat: the device's own attitude (BNO055 in a fusion mode)
};

struct Sample {
    std::uint32_t device = 0;  ///< device slot, assigned by the device manager
    std::uint64_t seq = 0;     ///< per-device sequence number, starts at 0, +1 per sample
    std::int64_t t_ns =
        0;        ///< CLOCK_MONOTONIC ns (the device's own clock mapped onto it where it has one)
    Vec3d gyr{};  ///< angular rate [rad/s], sensor frame
    Vec3d acc{};  ///< specific force [m/s²], sensor frame
    Vec3d mag{};  ///< magnetic field [µT], sensor frame
    double temp_c = NAN;  ///< die temperature [°C]
    /// The device's own attitude quaternion w, x, y, z in its own convention (not mounted).
    std::array<double, 4> dev_quat{1, 0, 0, 0};
    std::uint8_t valid = 0;  ///< SampleField bits

    bool has(SampleField f) const { return (valid & f) != 0; }
};

}  // namespace imud
