// Register-level model of the MEMSIC MMC5983MA (datasheet rev A), an AuxChipModel.
// Modelled: product ID 0x30 (settable), Status reset 0x10 (OTP read done), the write-only
// Internal Control 0..3 (read back 0), SW_RST (everything back to reset), TM_M (one
// measurement at once) and TM_T (temperature), SET / RESET pulses (counted), continuous mode
// (Cmm_en with Cm_freq 1..1000 Hz), the 18-bit outputs (16384 counts/gauss, 131072 = 0 gauss,
// saturated at ±8 gauss) split over Xout0/1, Yout0/1, Zout0/1 and XYZout2, Meas_M_Done /
// Meas_T_Done set per measurement and cleared by writing 1, Tout (0.8 °C/LSB, 0 = -75 °C).
// Not modelled: the BW-limited maximum rates, interrupts, self-test, OTP, SPI 3-wire.
#pragma once

#include <array>
#include <cstdint>

#include "tests/chip_models/invensense_model_util.hpp"

namespace imud::models {

class Mmc5983maModel final : public AuxChipModel {
public:
    Mmc5983maModel() { reset(); }
    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    void reset();
    void advance(double dt_s, const Vec3d& field_ut) override;
    /// Stored registers (the write-only controls included, as last written).
    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg & 0x3f]; }
    double odr_hz() const;
    static constexpr double kLsbUt = 100.0 / 16384;

    std::uint8_t product_id = 0x30;
    double temp_c = 25;
    std::uint64_t readings_produced = 0;
    std::uint64_t set_pulses = 0, reset_pulses = 0;

private:
    void measure(const Vec3d& field_ut);
    std::array<std::uint8_t, 64> regs_{};
    Vec3d last_field_{};
    double phase_s_ = 0;
};

}  // namespace imud::models
