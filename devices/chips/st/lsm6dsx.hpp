// ST LSM6DSO / LSM6DSOX / ISM330DHCX chip core (one register map, lsm6dsx_regs.hpp).
//
// Probe: FUNC_CFG_ACCESS = 0 (the user page: a previous user may have left the embedded-function
// or sensor-hub page selected); WHO_AM_I (0x6c LSM6DSO/DSOX, 0x6b ISM330DHCX: the other known
// value is a warning and the chip runs as what was found; anything else an error, nothing
// written but FUNC_CFG_ACCESS); CTRL3_C SW_RESET polled until it clears (≤ 100 × 1 ms); CTRL3_C
// BDU + IF_INC; SPI: CTRL4_C I2C_disable; CTRL9_XL bit 1 (I3C off on the DSO/DSOX, DEVICE_CONF
// on the DHCX); gyro data-ready on INT1; CTRL1_XL, CTRL2_G; FIFO: BDR_XL = BDR_GY = the ODR,
// temperature batched at 12.5 Hz, bypass (empties it) then continuous mode.
//
// Reading (fifo=1): FIFO_STATUS1..2 (one 2-byte read; FIFO_OVR_LATCHED: the chip overwrote
// words, fifo_overflow, counted), then DIFF_FIFO words from FIFO_DATA_OUT_TAG in bursts of whole
// 7-byte words (the address wraps from 0x7e back to 0x78 per word). Words are sorted by tag:
// gyro and accelerometer pair into a sample (a second word of one kind before its partner
// arrives replaces the first, counted "fifo_unpaired"; half a pair waits for the next read),
// temperature goes on the next sample, other tags are skipped ("fifo_other_tags").
// fifo=0: STATUS_REG; with GDA one 14-byte burst OUT_TEMP_L .. OUTZ_H_A.
//
// URI keys: fifo (0/1), mag (none or a mag_table() row: LIS3MDL, LIS2MDL, MMC5983MA boards),
// mag_bus (host: the magnetometer is on the same I2C bus; shub: on the chip's own aux pins,
// reached through its sensor hub, lsm6dsx_shub.hpp: lis2mdl, lis3mdl, lis3mdl_1c), shub_pullup
// (0/1: the hub's internal pull-ups on SDx/SCx, SHUB_PU_EN; only with mag_bus=shub), self_test
// (0/1: lsm6dsx_selftest.hpp at the probe, after CTRL9_XL; a failure is an error), and the
// controls odr, accel_range, gyro_range as initial values. With the hub, sensor-hub words
// (tag 0x0e) in the FIFO put the field on the next sample; fifo=0 polls SENSOR_HUB_1..6.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

extern const char* const kLsm6dsxOptionKeys[];
inline constexpr std::uint8_t kLsm6dsxDefaultAddress = 0x6a;
inline constexpr bus::BusQuirks kLsm6dsxI2cQuirks{0x00, 0x00};
inline constexpr bus::BusQuirks kLsm6dsxSpiQuirks{0x80, 0x00};

std::unique_ptr<ChipDriver> make_lsm6dso(ChipArgs args);
std::unique_ptr<ChipDriver> make_lsm6dsox(ChipArgs args);
std::unique_ptr<ChipDriver> make_ism330dhcx(ChipArgs args);
/// `variant` ("lsm6dso", "lsm6dsox", "ism330dhcx") with the sensor hub's waits given by
/// `sleep` (tests run the register model in it); nullptr sleeps for real.
std::unique_ptr<ChipDriver> make_lsm6dsx(ChipArgs args, const std::string& variant,
                                         std::function<void(std::chrono::microseconds)> sleep);

}  // namespace imud::chips
