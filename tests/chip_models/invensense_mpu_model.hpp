// MPU-6050 / MPU-6500 / MPU-9250 register model (RM-MPU-6000A rev 4.2, MPU-6500 register map
// rev 2.1, RM-MPU-9250A-00 rev 1.6): reset values (all 0 but PWR_MGMT_1 — 0x40 on the 6050,
// 0x01 on the 6500/9250 — and WHO_AM_I), H_RESET that stays set for `reset_busy_reads` reads of
// PWR_MGMT_1 (writes to anything else are ignored meanwhile), SLEEP, SMPLRT_DIV/CONFIG/
// GYRO_CONFIG/ACCEL_CONFIG, samples at the configured rate into the data registers and the FIFO
// (FIFO_EN order = register order, FIFO_COUNTH latching COUNTL, FIFO_R_W pops and the address
// stays on it, host writes to FIFO_R_W append, overflow at 1024 / 512 bytes with
// INT_STATUS.FIFO_OFLOW_INT, oldest data overwritten unless CONFIG.FIFO_MODE on the 6500/9250),
// INT_STATUS cleared by reading, and the aux I2C bus: the bypass (INT_PIN_CFG.BYPASS_EN with
// USER_CTRL.I2C_MST_EN clear, register 55) and the I2C master (SLV0 read each sample into
// EXT_SENS_DATA and the FIFO; SLV4 single-byte transfers, done at once rather than in the next
// sample cycle, with I2C_MST_STATUS.SLV4_DONE / SLV4_NACK), and the 6500/9250 self-test: factory
// codes in SELF_TEST_X/Y/Z_GYRO (0-2) and _ACCEL (13-15), kept through a reset, and the force of
// GYRO_CONFIG / ACCEL_CONFIG [7:5] adding the factory response 2620·1.01^(code−1) LSB at ±250 dps
// / ±2 g (AN-MPU-6500A-02) times `st_gain` per axis (1: a healthy chip; 0.3 or 2: a failing one).
// Motion detection, FSYNC and SLV1..3 are not modelled.
#pragma once

#include <array>
#include <deque>
#include <map>
#include <memory>

#include "tests/chip_models/ak8963_model.hpp"
#include "tests/chip_models/invensense_model_util.hpp"

namespace imud::models {

enum class InvMpuModelChip { mpu6050, mpu6500, mpu9250 };

class InvMpuModel final : public RegisterModel {
public:
    explicit InvMpuModel(InvMpuModelChip chip);
    ~InvMpuModel() override;

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    std::uint8_t next_register(std::uint8_t reg) const override;

    /// Wires `chip` to the aux bus at `address`; `map` takes the host frame to the chip's axes.
    /// The chip must outlive this model.
    void attach_aux(std::uint8_t address, AuxChipModel& chip, AxisMap map = {});
    /// The aux chip at `address` as the host sees it through the bypass: every access throws
    /// bus::BusError (a NACK) unless the bypass is open. Owned by this model.
    RegisterModel& bypass_port(std::uint8_t address);
    bool bypass_open() const;

    /// Lets `dt_s` pass with the given motion [rad/s, m/s² specific force], field [µT, host frame]
    /// and die temperature [°C]: samples at the output rate, quantized at the configured scale.
    void advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2, const Vec3d& mag_ut,
                 double temp_c);

    /// Register contents without side effects (for the i2c-stub player and the tests).
    std::uint8_t peek(std::uint8_t reg) const { return regs_[reg]; }
    /// Sets a register without side effects.
    void poke(std::uint8_t reg, std::uint8_t value) { regs_[reg] = value; }
    std::size_t fifo_bytes() const { return fifo_.size(); }
    std::size_t fifo_capacity() const;
    double odr_hz() const;
    bool sleeping() const;

    int reset_busy_reads = 2;
    std::uint64_t samples = 0;
    /// Factory self-test codes, accel x y z then gyro x y z (6500/9250; read back at 13-15, 0-2).
    std::array<std::uint8_t, 6> st_codes{120, 125, 130, 170, 180, 165};
    /// Self-test response over the factory one, accel x y z then gyro x y z.
    std::array<double, 6> st_gain{1, 1, 1, 1, 1, 1};
    /// The response of an axis whose code is 0 [mg for accel, dps for gyro].
    double st_zero_accel_mg = 450, st_zero_gyro_dps = 100;

private:
    class BypassPort;
    struct Aux {
        AuxChipModel* chip;
        AxisMap map;
    };

    void hard_reset();
    Vec3d st_force(std::uint8_t config, std::size_t first, double lsb_at_fs0) const;
    void sample(const Vec3d& gyr, const Vec3d& acc, double temp_c);
    void run_slv0();
    void run_slv4();
    void push_fifo(std::uint8_t b);
    AuxChipModel* aux_at(std::uint8_t address);

    InvMpuModelChip chip_;
    std::array<std::uint8_t, 256> regs_{};
    std::deque<std::uint8_t> fifo_;
    std::uint8_t last_pop_ = 0;
    std::uint16_t latched_count_ = 0;
    int busy_ = 0;
    double t_ = 0;
    std::map<std::uint8_t, Aux> aux_;
    std::map<std::uint8_t, std::unique_ptr<BypassPort>> ports_;
};

/// An MPU-9250 package: the MPU die and the AK8963 at 0x0c, with the AK8963's axes as the
/// MPU-9250 product spec's orientation figure draws them (x_ak = y, y_ak = x, z_ak = -z).
struct Mpu9250Model {
    Mpu9250Model();
    InvMpuModel mpu{InvMpuModelChip::mpu9250};
    Ak8963Model ak;
};

}  // namespace imud::models
