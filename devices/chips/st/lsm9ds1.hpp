// The ST LSM9DS1 chip core: accelerometer/gyroscope and magnetometer, which are two devices on
// the bus (I2C: two addresses; SPI: two chip selects). The core owns both RegisterBus objects
// and never learns which bus they are on (datasheet DocID025715 Rev 3).
//
// Frames: gyro and accel come out in the accelerometer/gyroscope frame of datasheet Figure 1.
// The magnetometer's axes in that figure point the other way along X (its Y and Z agree), so
// the core reports the field as (-m_x, m_y, m_z): all three vectors of a Sample are in the same
// (A/G) frame.
//
// Reading: with `fifo` on (default) the FIFO runs in continuous mode (3.5.3) and read() drains
// the FSS unread levels of FIFO_SRC, each one a gyro burst (OUT_X_L_G, 6 bytes) and an accel
// burst (OUT_X_L_XL, 6 bytes); OVRN reports an overflow. With fifo=0 read() takes the data
// registers once when STATUS_REG says a new set is there. Temperature (OUT_TEMP) and a new
// magnetometer reading (STATUS_REG_M ZYXDA, at the magnetometer's own ODR) are attached to the
// newest sample of a read. A magnetometer transfer that fails is counted (stats "mag_errors")
// and the sample goes out without a field; an accelerometer/gyroscope failure throws BusError.
// Counters: fifo_overflows, mag_overruns (STATUS_REG_M ZYXOR: a reading was overwritten
// unread), mag_errors.
//
// URI keys (ChipArgs::options): ag_addr, mag_addr (hex, I2C only: 6a/6b and 1c/1e; ag_addr
// reopens the A/G device through the aux opener, the same as the backend's addr=), fifo (0/1),
// and the controls odr, accel_range, gyro_range, mag_range, mag_odr as initial values.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

/// The `chip=lsm9ds1` URI keys, nullptr-terminated (ChipEntry::option_keys).
extern const char* const kLsm9ds1OptionKeys[];

/// The accelerometer/gyroscope address with SDO_A/G high, as on most boards (0x6a with it low).
inline constexpr std::uint8_t kLsm9ds1DefaultAddress = 0x6b;

/// What the bus glue sets for the accelerometer/gyroscope device. On I2C and SPI alike bursts
/// auto-increment through CTRL_REG8 IF_ADD_INC, so no burst flag; SPI reads set bit 7 (5.2).
inline constexpr bus::BusQuirks kLsm9ds1AgI2cQuirks{0x00, 0x00};
inline constexpr bus::BusQuirks kLsm9ds1AgSpiQuirks{0x80, 0x00};
/// What the core asks of open_aux() for the magnetometer: the sub-address MSB on I2C (5.1.1),
/// the read bit plus the MS bit on SPI (5.3).
inline constexpr bus::BusQuirks kLsm9ds1MagI2cQuirks{0x00, 0x80};
inline constexpr bus::BusQuirks kLsm9ds1MagSpiQuirks{0x80, 0x40};

/// Builds the core. Parses and checks the options (DeviceError naming the key); touches no
/// register until probe(). Throws DeviceError when there is no magnetometer bus to open.
std::unique_ptr<ChipDriver> make_lsm9ds1(ChipArgs args);
/// The same with the self-test's waits done by `sleep` (tests run a model there).
std::unique_ptr<ChipDriver> make_lsm9ds1(ChipArgs args,
                                         std::function<void(std::chrono::microseconds)> sleep);

}  // namespace imud::chips
