// The Bosch BNO055 chip core (datasheet BST-BNO055-DS000): a 9-axis sensor with its own
// fusion processor, here read as a plain IMU through the RegisterBus (I2C at 0x28/0x29, or the
// chip's UART protocol: devices/serial/bno055_uart_bus).
//
// Modes (URI key and control `mode`): `amg` (default) runs the sensors without fusion and imud's
// estimator does the rest; `ndof` runs the chip's 9-axis fusion, whose quaternion (QUA_DATA,
// 2^14 LSB per unit) is attached to each sample as the device's own attitude (kHasDevQuat),
// beside the raw readings, which the chip compensates in its fusion modes.
//
// probe(): PAGE_ID 0, identity (CHIP_ID 0xa0 is required; ACC/MAG/GYR_ID other than
// 0xfb/0x32/0x0f are reported as a warning), the power-on self-test result ST_RESULT 0x36
// (a failed part is a warning), CONFIG mode, normal power, internal clock, SI
// units (m/s², rad/s, °C), the saved calibration profile if one was given (restore_state, the
// 22 bytes 0x55..0x6a, writable only in CONFIG mode), then the operating mode. Each mode
// change waits its switching time (table 3-6).
//
// read(): one 51-byte burst from ACC_DATA 0x08 to SYS_ERR 0x3a per poll: accel, mag, gyro,
// quaternion, temperature, CALIB_STAT and SYS_STATUS/SYS_ERR. The chip has no FIFO and no
// "new magnetometer reading" flag; a magnetometer reading is marked fresh when it differs from
// the last one (the magnetometer runs at 10..30 Hz, the poll at 100 Hz).
//
// Calibration: CALIB_STAT's four 2-bit levels are counters calib_sys/_gyr/_acc/_mag in stats().
// The chip calibrates itself in its fusion modes only; when all four reach 3, the core reads
// the profile once (CONFIG mode for about 30 ms, then back) and saved_state() returns it
// ("bno055-calib:" and 44 hex digits) for the daemon to keep with the device's state.
#pragma once

#include <memory>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

/// The `chip=bno055` URI keys, nullptr-terminated: mode (amg|ndof).
extern const char* const kBno055OptionKeys[];

/// ChipEntry::make for `chip=bno055`. Checks the options; touches no register until probe().
std::unique_ptr<ChipDriver> make_bno055(ChipArgs args);

/// The saved_state() text of a 22-byte profile, and back (nullopt-like false for anything else).
std::string bno055_profile_text(const std::uint8_t* profile);
bool bno055_profile_parse(const std::string& text, std::uint8_t* profile);

}  // namespace imud::chips
