// Register-level model of the ST LSM9DS1 (datasheet DocID025715 Rev 3): the accelerometer/
// gyroscope device and the magnetometer device, each a RegisterModel for its own ModelBus.
//
// Modelled: reset values of the control registers (register map, section 6), WHO_AM_I 0x68 and
// WHO_AM_I_M 0x3d (settable, to play another chip), CTRL_REG8 SW_RESET and CTRL_REG2_M
// SOFT_RST (every register back to its reset value, the bit self-clears), auto-increment only
// while CTRL_REG8 IF_ADD_INC is set, the gyro ODR (with the gyro on, the accelerometer samples
// at the same rate, 3.1), FS_G / FS_XL / FS scaling (Table 3), STATUS_REG GDA/XLDA/TDA,
// OUT_TEMP (16 LSB/°C, 0 at 25 °C), the 32-level FIFO (3.5) in bypass, FIFO and continuous
// mode with FIFO_SRC FSS count, FTH and OVRN, and the magnetometer's DO rate, continuous and
// single mode, STATUS_REG_M ZYXDA/ZYXOR.
//
// One FIFO level is a gyro set and an accel set. The output registers show the oldest level;
// reading OUT_Z_H_XL (0x2d), the last byte of the level, moves the FIFO on: the reading order
// gyro then accel that ST's and others' drivers use. The accelerometer and gyroscope self-test
// (CTRL_REG10 ST_XL, ST_G) adds `st_accel_mg` / `st_gyro_dps` per axis to the output (inside
// ST's limits by default; set one outside to play a failing chip). Not modelled: interrupts,
// activity/inactivity, the magnetometer self-test, BLE (big-endian data), the magnetometer's
// offset registers.
#pragma once

#include <array>
#include <cstdint>
#include <deque>

#include "devices/sample.hpp"
#include "tests/chip_models/register_model.hpp"

namespace imud::models {

class Lsm9ds1AgModel final : public RegisterModel {
public:
    Lsm9ds1AgModel() { reset(); }

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    std::uint8_t next_register(std::uint8_t reg) const override;

    /// Power-on / SW_RESET state (FIFO empty).
    void reset();
    /// Runs the sensors for dt_s seconds: one output set per gyro ODR period, gyro [rad/s] and
    /// acceleration [m/s²] in the A/G frame, quantised with the configured full scale.
    void advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2, double temp_c);

    /// A register as stored, without read side effects.
    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg & 0x7f]; }
    std::size_t fifo_level() const { return fifo_.size(); }
    double odr_hz() const;

    std::uint8_t who_am_i = 0x68;
    std::uint64_t sets_produced = 0;
    /// The self-test force per axis [mg] and [dps] (ST's limits: 70..1500 mg, 200..800 dps).
    std::array<double, 3> st_accel_mg{600, 550, 700};
    std::array<double, 3> st_gyro_dps{400, 450,
                                      420};  ///< output sets the sensors made since construction

private:
    using Level = std::array<std::uint8_t, 12>;  // OUT_X_L_G..OUT_Z_H_G, OUT_X_L_XL..OUT_Z_H_XL
    bool fifo_on() const;
    const Level& shown() const { return fifo_on() && !fifo_.empty() ? fifo_.front() : current_; }

    std::array<std::uint8_t, 128> regs_{};
    std::deque<Level> fifo_;
    Level current_{};
    bool ovrn_ = false;
    double phase_s_ = 0;
};

class Lsm9ds1MagModel final : public RegisterModel {
public:
    Lsm9ds1MagModel() { reset(); }

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;

    void reset();
    /// Runs the magnetometer for dt_s seconds; the field [µT] in the magnetometer's own frame.
    void advance(double dt_s, const Vec3d& field_ut_chip);

    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg & 0x7f]; }
    double odr_hz() const;

    std::uint8_t who_am_i = 0x3d;
    std::uint64_t readings_produced = 0;

private:
    void measure(const Vec3d& field_ut_chip);

    std::array<std::uint8_t, 128> regs_{};
    double phase_s_ = 0;
};

/// Both devices and the trajectory that drives them.
class Lsm9ds1Model {
public:
    /// gyr, acc and mag in the A/G frame; the magnetometer device gets the field in its own
    /// frame, X reversed (datasheet Figure 1).
    void advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2, const Vec3d& mag_ut,
                 double temp_c) {
        ag.advance(dt_s, gyr_rad_s, acc_m_s2, temp_c);
        mag.advance(dt_s, {-mag_ut[0], mag_ut[1], mag_ut[2]});
    }

    Lsm9ds1AgModel ag;
    Lsm9ds1MagModel mag;
};

/// One LSB of each full scale in SI, for tests that compare within one LSB.
double lsm9ds1_accel_lsb(std::uint8_t ctrl_reg6_xl);  ///< [m/s²]
double lsm9ds1_gyro_lsb(std::uint8_t ctrl_reg1_g);    ///< [rad/s]
double lsm9ds1_mag_lsb(std::uint8_t ctrl_reg2_m);     ///< [µT]

}  // namespace imud::models
