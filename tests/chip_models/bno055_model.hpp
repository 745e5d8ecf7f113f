// Register-level model of the Bosch BNO055 (datasheet BST-BNO055-DS000, section 4), page 0.
// Modelled: identity registers 0x00..0x03, PAGE_ID (page 1 reads 0 and ignores writes, except
// PAGE_ID), OPR_MODE with its switching times (table 3-6: 7 ms out of CONFIG, 19 ms into it; a
// write that arrives sooner is counted in `early_writes` and ignored, as the chip is busy),
// configuration and calibration registers (UNIT_SEL, PWR_MODE, 0x55..0x6a) writable only in
// CONFIG mode (other writes counted in `refused_writes` and ignored), data registers driven
// by advance(): accel, mag, gyro at UNIT_SEL's scales, the quaternion in NDOF mode, TEMP,
// CALIB_STAT and ST_RESULT (settable), SYS_STATUS (0 in CONFIG, 5 fusion, 6 no fusion). Not
// modelled: page 1 sensor configuration, interrupts, self-test, the fusion itself (the quaternion
// given to advance() is what the chip shows).
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include "devices/sample.hpp"
#include "tests/chip_models/register_model.hpp"

namespace imud::models {

class Bno055Model final : public RegisterModel {
public:
    Bno055Model() { reset(); }

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;

    void reset();
    /// The chip's readings now: sensor frame, SI; quat (w, x, y, z) shown in NDOF mode only.
    void set_readings(const Vec3d& acc, const Vec3d& gyr, const Vec3d& mag, double temp_c,
                      const std::array<double, 4>& quat);
    std::uint8_t mode() const { return regs_[0x3d]; }
    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg & 0x7f]; }

    std::uint8_t chip_id = 0xa0;
    std::uint8_t calib_stat = 0;
    std::uint8_t st_result = 0x0f;  ///< ST_RESULT: every part of the power-on self-test passed
    /// Every OPR_MODE value written and accepted, in order; every calibration-area write in
    /// CONFIG mode (register, value) with the mode it came in.
    std::vector<std::uint8_t> modes;
    std::vector<std::pair<std::uint8_t, std::uint8_t>> calib_writes;
    int early_writes = 0, refused_writes = 0;
    bool enforce_timing = true;  ///< off for players that cannot keep the chip's pace

private:
    bool busy() const;
    std::array<std::uint8_t, 128> regs_{};
    std::uint8_t page_ = 0;
    std::chrono::steady_clock::time_point switched_{};
    int switch_ms_ = 0;
};

}  // namespace imud::models
