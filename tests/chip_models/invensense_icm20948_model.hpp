// ICM-20948 register model (DS-000189 v1.3 register map and register descriptions): four banks
// selected by REG_BANK_SEL (0x7f in every bank), reset values (WHO_AM_I 0xEA, LP_CONFIG 0x40,
// PWR_MGMT_1 0x41 = asleep, GYRO_CONFIG_1 and ACCEL_CONFIG 0x01), DEVICE_RESET that stays set
// for `reset_busy_reads` reads, samples at 1.125 kHz / (1 + GYRO_SMPLRT_DIV) into the data
// registers (accel, gyro, temp) and the FIFO (FIFO_EN_2 / FIFO_EN_1 in register order, 512 bytes,
// FIFO_COUNTH latching, FIFO_R_W pops, FIFO_RST, stream or snapshot FIFO_MODE, INT_STATUS_2
// overflow), INT_STATUS_1.RAW_DATA_0_RDY cleared by reading, and the AK09916 on the aux bus
// through the bypass or the I2C master (bank 3 SLV0 each sample, SLV4 at once).
// Self-test: factory codes in bank 1 (SELF_TEST_X/Y/Z_GYRO 0x02-0x04, _ACCEL 0x0e-0x10) and the
// force of bank 2's GYRO_CONFIG_2 [5:3] and ACCEL_CONFIG_2 [4:2], adding the factory response
// 2620·1.01^(code−1) LSB at ±250 dps / ±2 g times `st_gain`, as InvMpuModel does.
// The accel divider is assumed equal to the gyro divider (the driver sets both); a model
// with independent rates would interleave the FIFO differently.
#pragma once

#include <array>
#include <deque>
#include <memory>

#include "tests/chip_models/ak09916_model.hpp"
#include "tests/chip_models/invensense_model_util.hpp"

namespace imud::models {

class Icm20948Model final : public RegisterModel {
public:
    Icm20948Model();
    ~Icm20948Model() override;

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    std::uint8_t next_register(std::uint8_t reg) const override;

    /// The AK09916 through the bypass (INT_PIN_CFG.BYPASS_EN, I2C_MST_EN clear), else NACK.
    RegisterModel& bypass_port();
    bool bypass_open() const;

    /// Same contract as InvMpuModel::advance; mag in the ICM's accel/gyro frame.
    void advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2, const Vec3d& mag_ut,
                 double temp_c);

    std::uint8_t peek(std::uint8_t bank, std::uint8_t reg) const {
        return regs_[bank & 3][reg & 0x7f];
    }
    std::uint8_t bank() const { return bank_; }
    std::size_t fifo_bytes() const { return fifo_.size(); }
    double odr_hz() const;

    Ak09916Model ak;
    /// The AK09916's axes in the ICM frame (DS-000189 orientation figure: x, -y, -z).
    AxisMap ak_map{{0, 1, 2}, {1, -1, -1}};
    int reset_busy_reads = 2;
    std::uint64_t samples = 0;
    /// Factory self-test codes, accel x y z then gyro x y z, and the response over the factory one.
    std::array<std::uint8_t, 6> st_codes{110, 115, 120, 160, 150, 155};
    std::array<double, 6> st_gain{1, 1, 1, 1, 1, 1};
    std::uint64_t bank_writes = 0;  ///< REG_BANK_SEL writes seen

private:
    class BypassPort;
    void hard_reset();
    double st_force(std::size_t axis, bool gyro) const;  // g or dps
    void sample(const Vec3d& gyr, const Vec3d& acc, double temp_c);
    void push_fifo(std::uint8_t b);
    void run_slv4();

    std::array<std::array<std::uint8_t, 128>, 4> regs_{};
    std::uint8_t bank_ = 0;
    std::deque<std::uint8_t> fifo_;
    std::uint8_t last_pop_ = 0;
    std::uint16_t latched_count_ = 0;
    int busy_ = 0;
    double t_ = 0;
    std::unique_ptr<BypassPort> port_;
};

}  // namespace imud::models
