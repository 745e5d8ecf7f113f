// The chip a player plays, seen from the player: the register models the far end of the bus
// reaches, one step of the trajectory at a time, and the resolution of what it outputs. An
// adapter over the register-level models of tests/chip_models/.
#pragma once

#include <cstdint>
#include <memory>

#include "tests/chip_models/register_model.hpp"
#include "tests/kernel/players/truth.hpp"

namespace imud::kernel_tier {

class PlayedImu {
public:
    virtual ~PlayedImu() = default;

    /// The IMU's register file (I2C address 0x68, or the SPI device).
    virtual models::RegisterModel& imu() = 0;
    /// A register without read side effects (to copy the file into i2c-stub).
    virtual std::uint8_t peek_imu(std::uint8_t reg) const = 0;
    /// The magnetometer at its own I2C address (the AK8963 behind the MPU-9250's bypass), or
    /// nullptr when the chip has none there.
    virtual models::RegisterModel* mag() = 0;
    virtual std::uint8_t peek_mag(std::uint8_t reg) const = 0;
    virtual std::uint8_t mag_address() const = 0;
    /// A fuse-ROM register of the magnetometer as its fuse-ROM mode shows it (0 if none).
    virtual std::uint8_t fuse_rom(std::uint8_t reg) = 0;

    /// Runs the chip for one output period at its configured rate with these inputs, so that
    /// exactly one new sample is in the data registers (and the FIFO, if enabled); fills the
    /// tolerances of `s` from the configured full-scale ranges.
    virtual void advance_one(TruthSample& s) = 0;
    /// Called after the player copied the new sample into i2c-stub: does to the models what the
    /// driver's read of it does to a real chip (INT_STATUS and the AK8963's ST2 read clear
    /// their ready bits), so the next sample's status bits come out as the chip's would.
    virtual void consumed() = 0;
    /// The output data rate the driver configured [Hz].
    virtual double odr_hz() const = 0;
};

/// The MPU-9250 + AK8963 player.
std::unique_ptr<PlayedImu> make_played_mpu9250();
/// The ICM-42688-P player (no magnetometer).
std::unique_ptr<PlayedImu> make_played_icm42688();
/// The LSM6DSOX player (no magnetometer).
std::unique_ptr<PlayedImu> make_played_lsm6dsox();
/// The BNO055 player (magnetometer in the same register file).
std::unique_ptr<PlayedImu> make_played_bno055();

}  // namespace imud::kernel_tier
