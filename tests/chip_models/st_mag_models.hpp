// Register-level models of the ST LIS3MDL (DS9871) and LIS2MDL (DS12144) magnetometers, as
// AuxChipModels (so they also sit behind an MPU model's bypass, or beside an ICM-42688 or
// LSM6DSOX model on the same bus).
//
// LIS3MDL: reset values (CTRL_REG1 0x10, CTRL_REG3 0x03 power-down, INT_CFG 0xe8), WHO_AM_I
// 0x3d (settable), SOFT_RST (registers back to reset, the bit self-clears) and REBOOT
// (self-clears), DO rates and FAST_ODR (1000/560/300/155 Hz by OM), continuous, single
// (then power-down, MD = 11) and power-down, FS scaling (6842/3421/2281/1711 LSB/gauss),
// saturation at ±32767, STATUS_REG ZYXDA and ZYXOR (a set not read before the next), cleared
// by reading OUT_Z_H, TEMP_OUT (8 LSB/°C, 0 at 25 °C) with TEMP_EN.
// LIS2MDL: reset values (CFG_REG_A 0x03 idle, INT_CTRL_REG 0xe0), WHO_AM_I 0x40 (settable),
// SOFT_RST / REBOOT self-clearing, ODR 10/20/50/100 Hz, continuous, single (then idle) and idle,
// 1.5 mgauss/LSB, the hard-iron OFFSET registers subtracted from the output, STATUS_REG
// Zyxda/Zyxor cleared by reading OUTZ_H, TEMP_OUT (8 LSB/°C, 0 at 25 °C).
// Not modelled: interrupts and thresholds, self-test, BLE, low-power noise, the LIS2MDL's LPF
// and set/reset offset behaviour (OFF_CANC is stored only).
#pragma once

#include <array>
#include <cstdint>

#include "tests/chip_models/invensense_model_util.hpp"

namespace imud::models {

class Lis3mdlModel final : public AuxChipModel {
public:
    Lis3mdlModel() { reset(); }
    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    void reset();
    void advance(double dt_s, const Vec3d& field_ut) override;
    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg & 0x7f]; }
    double odr_hz() const;
    double lsb_ut() const;
    void set_temperature(double c) { temp_c_ = c; }

    std::uint8_t who_am_i = 0x3d;
    std::uint64_t readings_produced = 0;

private:
    void measure(const Vec3d& field_ut);
    std::array<std::uint8_t, 128> regs_{};
    double phase_s_ = 0;
    double temp_c_ = 25;
};

class Lis2mdlModel final : public AuxChipModel {
public:
    Lis2mdlModel() { reset(); }
    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    void reset();
    void advance(double dt_s, const Vec3d& field_ut) override;
    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg & 0x7f]; }
    double odr_hz() const;
    static constexpr double kLsbUt = 0.15;

    std::uint8_t who_am_i = 0x40;
    std::uint64_t readings_produced = 0;

private:
    void measure(const Vec3d& field_ut);
    std::array<std::uint8_t, 128> regs_{};
    double phase_s_ = 0;
};

}  // namespace imud::models
