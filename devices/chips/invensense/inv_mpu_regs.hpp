// MPU-6050 / MPU-6500 / MPU-9250 register addresses and bits (RM-MPU-6000A rev 4.2 register
// map, MPU-6500 register map rev 2.1, RM-MPU-9250A-00 rev 1.6 register map). The three share this
// layout; what differs (ACCEL_CONFIG2, I2C_IF_DIS, FIFO size, temperature) is in the variant table.
#pragma once

#include <cstdint>

namespace imud::chips::inv::mpu {

// MPU-6500 / MPU-9250 factory self-test codes (registers 0-2 and 13-15), one byte per axis.
inline constexpr std::uint8_t kSelfTestXGyro = 0x00;
inline constexpr std::uint8_t kSelfTestXAccel = 0x0d;
/// GYRO_CONFIG / ACCEL_CONFIG [7:5]: the self-test force on x, y, z.
inline constexpr std::uint8_t kSelfTestXyz = 0xe0;
inline constexpr std::uint8_t kSmplrtDiv = 0x19;
inline constexpr std::uint8_t kConfig = 0x1a;       ///< [2:0] DLPF_CFG, bit 6 FIFO_MODE (6500)
inline constexpr std::uint8_t kGyroConfig = 0x1b;   ///< [4:3] FS_SEL
inline constexpr std::uint8_t kAccelConfig = 0x1c;  ///< [4:3] AFS_SEL
inline constexpr std::uint8_t kAccelConfig2 =
    0x1d;  ///< 6500/9250: [3] ACCEL_FCHOICE_B, [2:0] A_DLPFCFG
inline constexpr std::uint8_t kFifoEn = 0x23;
inline constexpr std::uint8_t kI2cMstCtrl = 0x24;
inline constexpr std::uint8_t kI2cSlv0Addr = 0x25;  ///< bit 7 = read
inline constexpr std::uint8_t kI2cSlv0Reg = 0x26;
inline constexpr std::uint8_t kI2cSlv0Ctrl = 0x27;  ///< bit 7 EN, [3:0] LENG
inline constexpr std::uint8_t kI2cSlv4Addr = 0x31;
inline constexpr std::uint8_t kI2cSlv4Reg = 0x32;
inline constexpr std::uint8_t kI2cSlv4Do = 0x33;
inline constexpr std::uint8_t kI2cSlv4Ctrl = 0x34;  ///< bit 7 EN
inline constexpr std::uint8_t kI2cSlv4Di = 0x35;
inline constexpr std::uint8_t kI2cMstStatus = 0x36;
inline constexpr std::uint8_t kIntPinCfg = 0x37;  ///< bit 1 BYPASS_EN
inline constexpr std::uint8_t kIntEnable = 0x38;
inline constexpr std::uint8_t kIntStatus = 0x3a;
inline constexpr std::uint8_t kAccelXoutH = 0x3b;  ///< accel 6, temp 2, gyro 6: 14 bytes
inline constexpr std::uint8_t kTempOutH = 0x41;
inline constexpr std::uint8_t kGyroXoutH = 0x43;
inline constexpr std::uint8_t kExtSensData00 = 0x49;
inline constexpr std::uint8_t kSignalPathReset = 0x68;
inline constexpr std::uint8_t kUserCtrl = 0x6a;
inline constexpr std::uint8_t kPwrMgmt1 = 0x6b;
inline constexpr std::uint8_t kPwrMgmt2 = 0x6c;
inline constexpr std::uint8_t kFifoCountH = 0x72;
inline constexpr std::uint8_t kFifoCountL = 0x73;
inline constexpr std::uint8_t kFifoRw = 0x74;
inline constexpr std::uint8_t kWhoAmI = 0x75;

// FIFO_EN (register 35): the data written per sample, in register order 59..96.
inline constexpr std::uint8_t kFifoEnTemp = 0x80;
inline constexpr std::uint8_t kFifoEnXg = 0x40;
inline constexpr std::uint8_t kFifoEnYg = 0x20;
inline constexpr std::uint8_t kFifoEnZg = 0x10;
inline constexpr std::uint8_t kFifoEnAccel = 0x08;
inline constexpr std::uint8_t kFifoEnSlv0 = 0x01;

// I2C_MST_CTRL (register 36): WAIT_FOR_ES holds data-ready until EXT_SENS_DATA is loaded;
// I2C_MST_CLK 13 = 400 kHz.
inline constexpr std::uint8_t kI2cMstWaitForEs = 0x40;
inline constexpr std::uint8_t kI2cMstClk400k = 0x0d;
inline constexpr std::uint8_t kSlvEn = 0x80;

inline constexpr std::uint8_t kIntPinBypassEn = 0x02;
inline constexpr std::uint8_t kIntEnFifoOflow = 0x10;
inline constexpr std::uint8_t kIntEnDataRdy = 0x01;
inline constexpr std::uint8_t kIntStatusFifoOflow = 0x10;
inline constexpr std::uint8_t kIntStatusDataRdy = 0x01;

// USER_CTRL (register 106).
inline constexpr std::uint8_t kUserFifoEn = 0x40;
inline constexpr std::uint8_t kUserI2cMstEn = 0x20;
inline constexpr std::uint8_t kUserI2cIfDis = 0x10;   ///< 6500/9250 (and MPU-6000): SPI only
inline constexpr std::uint8_t kUserFifoReset = 0x04;  ///< clears itself
inline constexpr std::uint8_t kUserI2cMstReset = 0x02;

// PWR_MGMT_1 (register 107).
inline constexpr std::uint8_t kPwrHReset = 0x80;  ///< clears itself when the reset is done
inline constexpr std::uint8_t kPwrSleep = 0x40;
inline constexpr std::uint8_t kPwrClkPll = 0x01;  ///< PLL with X gyro (6050) / auto-select (6500)

}  // namespace imud::chips::inv::mpu
