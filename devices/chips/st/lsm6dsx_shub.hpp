// The LSM6DSO / LSM6DSOX / ISM330DHCX sensor hub: the chip's own I2C master on its aux pins
// (SDx/SCx), for boards that wire a magnetometer there (`mag=<row>&mag_bus=shub`). Registers in
// the sensor-hub page (FUNC_CFG_ACCESS SHUB_REG_ACCESS), see lsm6dsx_regs.hpp; the procedure from
// the datasheets (DS13083 / DS12140 "sensor hub") and ST's AN5272; the kernel's st_lsm6dsx_shub.c
// does the same steps.
//
// The hub runs one cycle per accelerometer sample (at most SHUB_ODR): it is only as fast as
// CTRL1_XL's ODR, and nothing happens with the accelerometer off.
//
// Configuring the magnetometer: ShubBus is a RegisterBus onto one slave, each transfer one SLV0
// one-shot (a read of ≤ 7 bytes into SENSOR_HUB_1.., or a single-byte write from DATAWRITE_SLV0
// with WRITE_ONCE), so the row's own MagDriver::probe() (devices/chips/mag/) configures it
// unchanged. Reading it: SLV0 then reads its 6 output bytes every cycle, into SENSOR_HUB_1..6
// (polled, `fifo=0`) and, with BATCH_EXT_SENS_0_EN, into the FIFO as tag 0x0e words (`fifo=1`).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips::lsm6dsx {

/// The waits of a one-shot; tests replace it with one that runs the register model.
using ShubSleep = std::function<void(std::chrono::microseconds)>;

/// A slave that did not answer (NACK) or a hub cycle that never ended; the host bus's own
/// failures stay plain BusErrors.
class ShubError : public bus::BusError {
public:
    using bus::BusError::BusError;
};

/// Registers of the slave at `address` on the hub's aux bus. Every transfer leaves the master
/// off, SLV0 cleared and the user page selected. Throws ShubError on a NACK (STATUS_MASTER
/// SLAVE0_NACK) or when the cycle never ends (accelerometer off?).
class ShubBus final : public bus::RegisterBus {
public:
    /// `host` is the chip's own bus (IF_INC on); `accel_hz` the rate of the hub's trigger;
    /// `quirks.burst_flag` goes into the sub-address of multi-byte reads (LIS3MDL: 0x80).
    ShubBus(bus::RegisterBus& host, std::uint8_t address, bus::BusQuirks quirks, double accel_hz,
            bool pullup, ShubSleep sleep);

    std::string name() const override;
    void read(std::uint8_t reg, std::span<std::uint8_t> out) override;
    void write(std::uint8_t reg, std::span<const std::uint8_t> data) override;
    std::size_t max_burst() const override { return 7; }  ///< NUMOP is 3 bits

private:
    /// Master on, wait for `done` in STATUS_MASTER_MAINPAGE, master off.
    void run(std::uint8_t master_config, std::uint8_t done, std::uint8_t reg);
    void select(std::uint8_t page);

    bus::RegisterBus& host_;
    std::uint8_t address_;
    bus::BusQuirks quirks_;
    std::chrono::microseconds period_;
    std::uint8_t pullup_;
    ShubSleep sleep_;
};

/// A magnetometer row the hub reads continuously: where its 6 output bytes start, their scale.
struct ShubMagSpec {
    const char* row;
    std::uint8_t out_reg;
    double ut_per_lsb;
};
/// The spec of `row`; throws DeviceError naming the rows the hub supports.
const ShubMagSpec& find_shub_mag(const std::string& chip, const std::string& row);

/// The magnetometer behind the hub, for the chip core.
class ShubMag {
public:
    /// Checks the row (a clear error for one the hub cannot read); touches no bus.
    ShubMag(std::string chip, const std::string& row, bool pullup);

    bool present() const { return open_; }
    /// Probes and configures the magnetometer through the hub, then starts SLV0 reading its
    /// output every cycle (batched into the FIFO when `batch`). A NACK is a DeviceError that
    /// says where the magnetometer was looked for.
    void open(bus::RegisterBus& host, double accel_hz, bool batch, const ShubSleep& sleep);
    /// The host's ODR changed: the hub runs at min(SHUB_ODR, ODR); recompute the polling.
    void set_host_odr(double hz);
    /// `fifo=0`: every ⌊ODR / hub rate⌋ samples, STATUS_MASTER_MAINPAGE (a NACK counts
    /// "mag_errors") and SENSOR_HUB_1..6, the field on the newest sample of out[first_new..].
    void poll(bus::RegisterBus& host, std::vector<Sample>& out, std::size_t first_new);
    /// A tag 0x0e FIFO word's 6 data bytes → µT (counted as a reading).
    Vec3d take_word(const std::uint8_t* data);
    void count_nack() { ++errors_; }
    void add_stats(std::map<std::string, std::uint64_t>& s) const;

private:
    std::string chip_;
    const MagEntry* entry_;
    const ShubMagSpec* spec_;
    bool pullup_;
    bool open_ = false;
    double shub_hz_ = 104;
    std::size_t every_ = 1, since_ = 0;
    std::uint64_t readings_ = 0, errors_ = 0;
};

}  // namespace imud::chips::lsm6dsx
