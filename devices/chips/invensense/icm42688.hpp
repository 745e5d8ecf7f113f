// TDK InvenSense ICM-42688-P (and ICM-42605, the same register map) chip core: identity, soft
// reset, configuration, the FIFO's 16-byte packets and the data registers, scaling to SI.
// Register map: icm42688_regs.hpp (datasheet DS-000347; the kernel's inv_icm42600 driver).
//
// Probe: REG_BANK_SEL = 0; WHO_AM_I (0x47 ICM-42688-P, 0x42 ICM-42605: the other known value
// is a warning and the chip runs as what was found; anything else an error); DEVICE_CONFIG
// SOFT_RESET, 1 ms, INT_STATUS RESET_DONE polled (≤ 20 polls); INTF_CONFIG0 = big-endian data and
// count in bytes + the unused interface switched off (SPI on I2C, I2C on SPI); INT1 push-pull
// active high pulsed, INT_ASYNC_RESET cleared, data-ready and FIFO-full on INT1; ranges, rates,
// UI filter; FIFO: accel + gyro + temperature (16-byte packets), stream mode, flushed; then
// PWR_MGMT0 gyro and accel low-noise, temperature on (and 200 µs without writes).
//
// Reading (fifo=1): INT_STATUS (FIFO_FULL: the FIFO is flushed, fifo_overflow), FIFO_COUNTH:L
// (bytes), ⌊count / 16⌋ packets from FIFO_DATA in bursts. A packet is decoded by its header:
// HEADER_MSG (empty) ends the read; accel + gyro, not 20-bit, is a sample; anything else means
// the packet boundaries are lost: flushed and counted ("fifo_bad_headers"). A packet whose
// accel or gyro reads -32768 (the sensor still starting) is dropped ("invalid_packets").
// fifo=0: INT_STATUS; with DATA_RDY one 14-byte burst TEMP_DATA1..GYRO_DATA_Z0.
// Banks: every register the core writes is in bank 0; the core still selects banks through one
// cached REG_BANK_SEL write per change, as the chip keeps the bank across transfers.
//
// Self-test (self_test=1, at the probe): TDK's procedure, ±250 dps / ±2 g at 1 kHz, means of 200
// sets with and without SELF_TEST_CONFIG, against the factory ST codes of banks 1 and 2; a
// failure is a DeviceError (see docs/chips.md).
//
// URI keys: fifo (0/1), mag (none or a mag_table() row on the same I2C bus), self_test (0/1),
// and the controls odr, accel_range, gyro_range, dlpf, aaf as initial values.
#pragma once

#include <cstdint>
#include <memory>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/inv_common.hpp"

namespace imud::chips {

extern const char* const kIcm426xxOptionKeys[];

inline constexpr std::uint8_t kIcm42688WhoAmI = 0x47;
inline constexpr std::uint8_t kIcm42605WhoAmI = 0x42;
/// AD0 low; 0x69 with it high.
inline constexpr std::uint8_t kIcm426xxDefaultAddress = 0x68;

std::unique_ptr<ChipDriver> make_icm42688(ChipArgs args);
std::unique_ptr<ChipDriver> make_icm42605(ChipArgs args);
/// With the waits replaced (tests).
std::unique_ptr<ChipDriver> make_icm426xx(ChipArgs args, std::uint8_t expected_who_am_i,
                                          inv::InvTiming timing);

}  // namespace imud::chips
