// ST LIS3MDL magnetometer (datasheet DS9871; I2C 0x1c with SDO/SA1 low, 0x1e high), a `mag=`
// companion. Registers: WHO_AM_I 0x0f = 0x3d, CTRL_REG1 0x20 (TEMP_EN, OM[6:5], DO[4:2],
// FAST_ODR, ST), CTRL_REG2 0x21 (FS[6:5], REBOOT bit 3, SOFT_RST bit 2), CTRL_REG3 0x22 (LP,
// SIM, MD[1:0]), CTRL_REG4 0x23 (OMZ[3:2], BLE), CTRL_REG5 0x24 (FAST_READ, BDU bit 6),
// STATUS_REG 0x27 (ZYXOR bit 7, ZYXDA bit 3), OUT_X_L..OUT_Z_H 0x28..0x2d little-endian,
// TEMP_OUT 0x2e. Multi-byte I2C reads need the sub-address MSB (0x80), the row's burst quirk.
//
// The driver: SOFT_RST, X/Y and Z ultra-high-performance mode, 80 Hz, ±4 gauss (6842 LSB/gauss),
// BDU, continuous. A reading is taken when ZYXDA is set (6-byte burst); ZYXOR counts
// "overruns". The field comes out in µT in the chip's own axes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

namespace lis3mdl {
inline constexpr std::uint8_t kAddrLow = 0x1c;
inline constexpr std::uint8_t kAddrHigh = 0x1e;
inline constexpr std::uint8_t kWhoAmI = 0x0f;
inline constexpr std::uint8_t kWhoAmIValue = 0x3d;
inline constexpr std::uint8_t kCtrlReg1 = 0x20;
inline constexpr std::uint8_t kCtrlReg2 = 0x21;
inline constexpr std::uint8_t kCtrlReg3 = 0x22;
inline constexpr std::uint8_t kCtrlReg4 = 0x23;
inline constexpr std::uint8_t kCtrlReg5 = 0x24;
inline constexpr std::uint8_t kStatusReg = 0x27;
inline constexpr std::uint8_t kOutXL = 0x28;
inline constexpr std::uint8_t kTempOutL = 0x2e;
inline constexpr std::uint8_t kIntCfg = 0x30;
inline constexpr std::uint8_t kAutoInc = 0x80;  ///< I2C sub-address MSB for multi-byte access
inline constexpr std::uint8_t kSoftRst = 0x04;
inline constexpr std::uint8_t kReboot = 0x08;
inline constexpr std::uint8_t kCtrl1Reset = 0x10;  ///< DO = 10 Hz
inline constexpr std::uint8_t kCtrl3Reset = 0x03;  ///< power-down
inline constexpr std::uint8_t kIntCfgReset = 0xe8;
inline constexpr std::uint8_t kStatusZyxor = 0x80;
inline constexpr std::uint8_t kStatusZyxda = 0x08;
inline constexpr std::uint8_t kBdu = 0x40;
/// DO[2:0] rates [Hz] (CTRL_REG1); FS[1:0] ±4/8/12/16 gauss at these LSB/gauss (table 3).
inline constexpr std::array<double, 8> kOdrHz = {0.625, 1.25, 2.5, 5, 10, 20, 40, 80};
inline constexpr std::array<double, 4> kLsbPerGauss = {6842, 3421, 2281, 1711};
}  // namespace lis3mdl

/// MagEntry::make for `mag=lis3mdl` (0x1e) and `mag=lis3mdl_1c`.
std::unique_ptr<MagDriver> make_lis3mdl(std::unique_ptr<bus::RegisterBus> bus);

}  // namespace imud::chips
