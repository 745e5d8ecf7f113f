// ST LIS2MDL magnetometer (datasheet DS12144; I2C 0x1e), a `mag=` companion. Registers:
// WHO_AM_I 0x4f = 0x40, CFG_REG_A 0x60 (COMP_TEMP_EN bit 7, REBOOT bit 6, SOFT_RST bit 5, LP
// bit 4, ODR[3:2] 10/20/50/100 Hz, MD[1:0]: 00 continuous, 01 single, 1x idle; reset 0x03),
// CFG_REG_B 0x61 (OFF_CANC bit 1, LPF bit 0), CFG_REG_C 0x62 (I2C_DIS bit 5, BDU bit 4, BLE
// bit 3), STATUS_REG 0x67 (Zyxor bit 7, Zyxda bit 3), OUTX_L..OUTZ_H 0x68..0x6d little-endian,
// TEMP_OUT 0x6e. Fixed ±50 gauss at 1.5 mgauss/LSB. The address increments on its own.
//
// The driver: SOFT_RST, BDU, offset cancellation (set/reset every ODR, as the datasheet asks
// for continuous mode), temperature compensation, 100 Hz continuous. Zyxda gates a 6-byte read;
// Zyxor counts "overruns". µT in the chip's own axes.
#pragma once

#include <cstdint>
#include <memory>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

namespace lis2mdl {
inline constexpr std::uint8_t kAddr = 0x1e;
inline constexpr std::uint8_t kOffsetXL = 0x45;
inline constexpr std::uint8_t kWhoAmI = 0x4f;
inline constexpr std::uint8_t kWhoAmIValue = 0x40;
inline constexpr std::uint8_t kCfgA = 0x60;
inline constexpr std::uint8_t kCfgB = 0x61;
inline constexpr std::uint8_t kCfgC = 0x62;
inline constexpr std::uint8_t kIntCtrl = 0x63;
inline constexpr std::uint8_t kStatusReg = 0x67;
inline constexpr std::uint8_t kOutXL = 0x68;
inline constexpr std::uint8_t kTempOutL = 0x6e;
inline constexpr std::uint8_t kCfgAReset = 0x03;  ///< idle
inline constexpr std::uint8_t kIntCtrlReset = 0xe0;
inline constexpr std::uint8_t kCompTempEn = 0x80;
inline constexpr std::uint8_t kReboot = 0x40;
inline constexpr std::uint8_t kSoftRst = 0x20;
inline constexpr std::uint8_t kOdr100 = 0x0c;
inline constexpr std::uint8_t kMdMask = 0x03;
inline constexpr std::uint8_t kOffCanc = 0x02;
inline constexpr std::uint8_t kBdu = 0x10;
inline constexpr std::uint8_t kStatusZyxor = 0x80;
inline constexpr std::uint8_t kStatusZyxda = 0x08;
inline constexpr double kOdrHz[4] = {10, 20, 50, 100};
inline constexpr double kMgaussPerLsb = 1.5;
}  // namespace lis2mdl

/// MagEntry::make for `mag=lis2mdl`.
std::unique_ptr<MagDriver> make_lis2mdl(std::unique_ptr<bus::RegisterBus> bus);

}  // namespace imud::chips
