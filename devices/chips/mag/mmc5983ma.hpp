// MEMSIC MMC5983MA magnetometer (datasheet rev A; I2C 0x30), a `mag=` companion. Registers:
// Xout0/Xout1, Yout0/Yout1, Zout0/Zout1 0x00..0x05 (bits 17..2 of each axis, high byte first),
// XYZout2 0x06 (bits 1..0 of X [7:6], Y [5:4], Z [3:2]), Tout 0x07, Status 0x08 (Meas_M_Done
// bit 0, Meas_T_Done bit 1, OTP_Read_Done bit 4; writing 1 clears a done bit), and the write-only
// Internal Control 0..3 at 0x09..0x0c: 0 (TM_M bit 0, TM_T bit 1, INT_meas_done_en bit 2, Set
// bit 3, Reset bit 4, Auto_SR_en bit 5), 1 (BW[1:0]: 100/200/400/800 Hz, SW_RST bit 7), 2
// (Cm_freq[2:0]: off, 1, 10, 20, 50, 100, 200, 1000 Hz; Cmm_en bit 3; Prd_set[6:4]; En_prd_set
// bit 7), 3 (St_enp, St_enm, Spi_3w). Product ID 0x2f = 0x30.
//
// Output: 18 bits, unsigned, 131072 = zero field, 16384 counts/gauss (±8 gauss). The driver:
// SW_RST (10 ms), a SET pulse, BW = 100 Hz, automatic set/reset at every measurement,
// continuous at 50 Hz. With Meas_M_Done the 7 bytes 0x00..0x06 are read in one burst and the
// bit is cleared by writing it. µT in the chip's own axes.
#pragma once

#include <cstdint>
#include <memory>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

namespace mmc5983ma {
inline constexpr std::uint8_t kAddr = 0x30;
inline constexpr std::uint8_t kXout0 = 0x00;
inline constexpr std::uint8_t kXyzOut2 = 0x06;
inline constexpr std::uint8_t kTout = 0x07;
inline constexpr std::uint8_t kStatus = 0x08;
inline constexpr std::uint8_t kControl0 = 0x09;
inline constexpr std::uint8_t kControl1 = 0x0a;
inline constexpr std::uint8_t kControl2 = 0x0b;
inline constexpr std::uint8_t kControl3 = 0x0c;
inline constexpr std::uint8_t kProductId = 0x2f;
inline constexpr std::uint8_t kProductIdValue = 0x30;
inline constexpr std::uint8_t kMeasMDone = 0x01;
inline constexpr std::uint8_t kMeasTDone = 0x02;
inline constexpr std::uint8_t kOtpReadDone = 0x10;
inline constexpr std::uint8_t kTmM = 0x01;
inline constexpr std::uint8_t kTmT = 0x02;
inline constexpr std::uint8_t kSet = 0x08;
inline constexpr std::uint8_t kReset = 0x10;
inline constexpr std::uint8_t kAutoSrEn = 0x20;
inline constexpr std::uint8_t kSwRst = 0x80;
inline constexpr std::uint8_t kCmmEn = 0x08;
inline constexpr std::uint8_t kEnPrdSet = 0x80;
inline constexpr std::uint8_t kCmFreq50 = 0x04;
/// Cm_freq[2:0] rates [Hz]; 0 = continuous mode off.
inline constexpr double kCmFreqHz[8] = {0, 1, 10, 20, 50, 100, 200, 1000};
inline constexpr double kCountsPerGauss = 16384;  ///< 18-bit output
inline constexpr std::int32_t kZeroOffset = 131072;
}  // namespace mmc5983ma

/// MagEntry::make for `mag=mmc5983ma`.
std::unique_ptr<MagDriver> make_mmc5983ma(std::unique_ptr<bus::RegisterBus> bus);

}  // namespace imud::chips
