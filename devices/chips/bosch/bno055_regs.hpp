// Bosch BNO055 registers and scales (datasheet BST-BNO055-DS000, section 4: register map of
// page 0, 3.6: units; checked against Linux drivers/iio/imu/bno055/bno055.c). Shared by the
// chip core and the register model (tests/chip_models/bno055_model).
#pragma once

#include <cstdint>

namespace imud::chips::bno055 {

inline constexpr std::uint8_t kI2cAddress = 0x28;     ///< COM3 low; 0x29 with it high
inline constexpr std::uint8_t kI2cAddressAlt = 0x29;  ///< COM3 high

// Page 0 (PAGE_ID 0x07 = 0). Identity registers 0x00..0x03 read the same on every unit.
inline constexpr std::uint8_t kChipId = 0x00;
inline constexpr std::uint8_t kChipIdValue = 0xa0;
inline constexpr std::uint8_t kAccIdValue = 0xfb;  ///< ACC_ID 0x01
inline constexpr std::uint8_t kMagIdValue = 0x32;  ///< MAG_ID 0x02
inline constexpr std::uint8_t kGyrIdValue = 0x0f;  ///< GYR_ID 0x03
inline constexpr std::uint8_t kPageId = 0x07;
inline constexpr std::uint8_t kAccData = 0x08;  ///< X, Y, Z little-endian int16
inline constexpr std::uint8_t kMagData = 0x0e;
inline constexpr std::uint8_t kGyrData = 0x14;
inline constexpr std::uint8_t kEulData = 0x1a;  ///< heading, roll, pitch
inline constexpr std::uint8_t kQuaData = 0x20;  ///< w, x, y, z
inline constexpr std::uint8_t kLiaData = 0x28;
inline constexpr std::uint8_t kGrvData = 0x2e;
inline constexpr std::uint8_t kTemp = 0x34;       ///< int8, 1 °C per LSB (UNIT_SEL bit 4 = 0)
inline constexpr std::uint8_t kCalibStat = 0x35;  ///< SYS[7:6] GYR[5:4] ACC[3:2] MAG[1:0]
/// Power-on self-test result (3.9.1), 1 = passed: ACC bit 0, MAG bit 1, GYR bit 2, MCU bit 3.
inline constexpr std::uint8_t kStResult = 0x36;
inline constexpr std::uint8_t kStAllPassed = 0x0f;
inline constexpr std::uint8_t kSysStatus = 0x39;  ///< 0 idle, 1 error, 5 fusion, 6 no fusion
inline constexpr std::uint8_t kSysErr = 0x3a;
inline constexpr std::uint8_t kUnitSel = 0x3b;
inline constexpr std::uint8_t kOprMode = 0x3d;
inline constexpr std::uint8_t kPwrMode = 0x3e;
inline constexpr std::uint8_t kSysTrigger = 0x3f;
inline constexpr std::uint8_t kCalibData = 0x55;  ///< ACC/MAG/GYR offsets, ACC/MAG radius
inline constexpr std::size_t kCalibLen = 22;      ///< 0x55..0x6a

/// One read covers ACC_DATA 0x08 through SYS_ERR 0x3a: data, temperature, calibration status
/// and system status in a single transfer.
inline constexpr std::uint8_t kBurstFirst = kAccData;
inline constexpr std::size_t kBurstLen = kSysErr - kAccData + 1;  // 51

// OPR_MODE values (table 3-5).
inline constexpr std::uint8_t kModeConfig = 0x00;
inline constexpr std::uint8_t kModeAmg = 0x07;
inline constexpr std::uint8_t kModeNdof = 0x0c;

inline constexpr std::uint8_t kPwrNormal = 0x00;
/// UNIT_SEL: m/s² (bit 0 = 0), rad/s (bit 1), degrees (bit 2 = 0), °C (bit 4 = 0), Windows
/// orientation (bit 7 = 0).
inline constexpr std::uint8_t kUnitSelGyrRps = 0x02;
inline constexpr std::uint8_t kSysSysStatusError = 1;

// Scales with UNIT_SEL = kUnitSelGyrRps (3.6.4).
inline constexpr double kAccLsbPerMs2 = 100.0;  ///< 1 m/s² = 100 LSB
inline constexpr double kMagLsbPerUt = 16.0;    ///< 1 µT = 16 LSB
inline constexpr double kGyrLsbPerRps = 900.0;  ///< 1 rad/s = 900 LSB (16 LSB per dps)
inline constexpr double kEulLsbPerDeg = 16.0;
inline constexpr double kQuaLsb = 16384.0;  ///< 1 quaternion unit = 2^14 LSB

/// Mode switching times (table 3-6): from CONFIG to any mode 7 ms, from any mode to CONFIG
/// 19 ms. The core waits a little longer than each.
inline constexpr int kToConfigMs = 20;
inline constexpr int kFromConfigMs = 8;

/// Output rate of the data registers: the fusion modes run at 100 Hz, and so do AMG's
/// gyroscope (32 Hz bandwidth) and accelerometer (62.5 Hz bandwidth) at their reset settings.
inline constexpr double kOdrHz = 100.0;

}  // namespace imud::chips::bno055
