// ST LSM9DS1 register map, bit fields and sensitivities (datasheet DocID025715 Rev 3), shared by
// the chip core (lsm9ds1.cpp) and the register-level model the tests drive
// (tests/chip_models/lsm9ds1_model.cpp). Section and table numbers are the datasheet's.
#pragma once

#include <array>
#include <cstdint>

namespace imud::chips::lsm9ds1 {

// --- Accelerometer/gyroscope device (I2C 0x6a/0x6b by SDO_A/G; map in section 6, bits in section
// 7) ---
inline constexpr std::uint8_t kAgAddrLow = 0x6a;   ///< SDO_A/G low (5.1.1, I2C operation)
inline constexpr std::uint8_t kAgAddrHigh = 0x6b;  ///< SDO_A/G high: most breakout boards
inline constexpr std::uint8_t kWhoAmI = 0x0f;      ///< section 7, WHO_AM_I
inline constexpr std::uint8_t kWhoAmIValue = 0x68;
inline constexpr std::uint8_t kInt1Ctrl = 0x0c;   ///< INT1_A/G routing: INT1_DRDY_G bit 1
inline constexpr std::uint8_t kCtrlReg1G = 0x10;  ///< ODR_G[7:5] FS_G[4:3] BW_G[1:0]
inline constexpr std::uint8_t kCtrlReg2G = 0x11;
inline constexpr std::uint8_t kCtrlReg3G = 0x12;
inline constexpr std::uint8_t kOutTempL = 0x15;    ///< 16 LSB/°C, 0 = 25 °C (Table 5)
inline constexpr std::uint8_t kStatusReg = 0x17;   ///< TDA bit 2, GDA bit 1, XLDA bit 0
inline constexpr std::uint8_t kOutXLG = 0x18;      ///< OUT_X_L_G .. OUT_Z_H_G (0x1d)
inline constexpr std::uint8_t kCtrlReg4 = 0x1e;    ///< gyro axis enables, reset 0x38
inline constexpr std::uint8_t kCtrlReg5Xl = 0x1f;  ///< accel axis enables, reset 0x38
inline constexpr std::uint8_t kCtrlReg6Xl = 0x20;  ///< ODR_XL[7:5] FS_XL[4:3] ...
inline constexpr std::uint8_t kCtrlReg7Xl = 0x21;
inline constexpr std::uint8_t kCtrlReg8 = 0x22;  ///< BOOT BDU ... IF_ADD_INC BLE SW_RESET
inline constexpr std::uint8_t kCtrlReg9 = 0x23;  ///< ... I2C_DISABLE FIFO_EN STOP_ON_FTH
inline constexpr std::uint8_t kCtrlReg10 = 0x24;
inline constexpr std::uint8_t kStatusReg2 = 0x27;  ///< same bits as 0x17
inline constexpr std::uint8_t kOutXLXl = 0x28;     ///< OUT_X_L_XL .. OUT_Z_H_XL (0x2d)
inline constexpr std::uint8_t kOutZHXl = 0x2d;
inline constexpr std::uint8_t kFifoCtrl = 0x2e;  ///< FMODE[7:5] FTH[4:0]
inline constexpr std::uint8_t kFifoSrc = 0x2f;   ///< FTH bit 7, OVRN bit 6, FSS[5:0]

inline constexpr std::uint8_t kCtrl10StG = 0x04;   ///< CTRL_REG10: gyro self-test
inline constexpr std::uint8_t kCtrl10StXl = 0x01;  ///< CTRL_REG10: accelerometer self-test
inline constexpr std::uint8_t kCtrl8Boot = 0x80;
inline constexpr std::uint8_t kCtrl8Bdu = 0x40;
inline constexpr std::uint8_t kCtrl8IfAddInc = 0x04;
inline constexpr std::uint8_t kCtrl8SwReset = 0x01;
inline constexpr std::uint8_t kCtrl8Reset = 0x04;  ///< reset value: IF_ADD_INC on (section 6 map)
inline constexpr std::uint8_t kInt1DrdyG = 0x02;
inline constexpr std::uint8_t kCtrl9I2cDisable = 0x04;
inline constexpr std::uint8_t kCtrl9FifoEn = 0x02;
inline constexpr std::uint8_t kStatusTda = 0x04;
inline constexpr std::uint8_t kStatusGda = 0x02;
inline constexpr std::uint8_t kStatusXlda = 0x01;
inline constexpr std::uint8_t kFifoModeBypass = 0x00;      ///< FMODE 000 (3.5.1), empties it
inline constexpr std::uint8_t kFifoModeFifo = 0x20;        ///< FMODE 001 (3.5.2)
inline constexpr std::uint8_t kFifoModeContinuous = 0xc0;  ///< FMODE 110 (3.5.3)
inline constexpr std::uint8_t kFifoModeMask = 0xe0;
inline constexpr std::uint8_t kFifoSrcFth = 0x80;
inline constexpr std::uint8_t kFifoSrcOvrn = 0x40;
inline constexpr std::uint8_t kFifoSrcFssMask = 0x3f;
inline constexpr std::size_t kFifoDepth = 32;  ///< levels of gyro+accel (3.5)

// --- Magnetometer device (I2C 0x1c/0x1e by SDO_M; bits in section 8) ---
inline constexpr std::uint8_t kMagAddrLow = 0x1c;
inline constexpr std::uint8_t kMagAddrHigh = 0x1e;
inline constexpr std::uint8_t kWhoAmIM = 0x0f;  ///< section 8, WHO_AM_I_M
inline constexpr std::uint8_t kWhoAmIMValue = 0x3d;
inline constexpr std::uint8_t kCtrlReg1M = 0x20;   ///< TEMP_COMP OM[6:5] DO[4:2] FAST_ODR ST
inline constexpr std::uint8_t kCtrlReg2M = 0x21;   ///< FS[6:5] REBOOT bit 3, SOFT_RST bit 2
inline constexpr std::uint8_t kCtrlReg3M = 0x22;   ///< I2C_DISABLE bit 7 ... MD[1:0]
inline constexpr std::uint8_t kCtrlReg4M = 0x23;   ///< OMZ[3:2] BLE
inline constexpr std::uint8_t kCtrlReg5M = 0x24;   ///< FAST_READ, BDU bit 6
inline constexpr std::uint8_t kStatusRegM = 0x27;  ///< ZYXOR bit 7, ZYXDA bit 3
inline constexpr std::uint8_t kOutXLM = 0x28;      ///< OUT_X_L_M .. OUT_Z_H_M (0x2d)
inline constexpr std::uint8_t kIntCfgM = 0x30;
inline constexpr std::uint8_t kCtrl1MReset = 0x10;  ///< DO = 10 Hz (section 6 map)
inline constexpr std::uint8_t kCtrl3MReset = 0x03;  ///< power-down (section 6 map)
inline constexpr std::uint8_t kCtrl1MTempComp = 0x80;
inline constexpr std::uint8_t kCtrl1MOmUltraHigh = 0x60;  ///< OM = 11, ultra-high performance
inline constexpr std::uint8_t kCtrl2MSoftRst = 0x04;
inline constexpr std::uint8_t kCtrl2MReboot = 0x08;
inline constexpr std::uint8_t kCtrl3MI2cDisable = 0x80;
inline constexpr std::uint8_t kCtrl3MContinuous = 0x00;  ///< MD = 00, continuous conversion
inline constexpr std::uint8_t kCtrl3MMdMask = 0x03;
inline constexpr std::uint8_t kCtrl4MOmzUltraHigh = 0x0c;
inline constexpr std::uint8_t kCtrl5MBdu = 0x40;
inline constexpr std::uint8_t kStatusMZyxor = 0x80;
inline constexpr std::uint8_t kStatusMZyxda = 0x08;
/// Sub-address MSB on I2C asks the magnetometer to auto-increment (5.1.1); on SPI the MS bit
/// (bit 1 of the first byte, 0x40) does the same (5.3).
inline constexpr std::uint8_t kMagI2cAutoInc = 0x80;
inline constexpr std::uint8_t kMagSpiMs = 0x40;

// --- Menus: index = register field value ---
/// Gyro ODR_G[2:0] = 1..6 (CTRL_REG1_G); 0 is power-down. With the gyro on, the accelerometer
/// runs at the same rate (3.1, operating modes), so one menu drives both.
inline constexpr std::array<double, 6> kOdrHz = {14.9, 59.5, 119, 238, 476, 952};
inline constexpr std::array<const char*, 6> kOdrNames = {"14.9", "59.5", "119",
                                                         "238",  "476",  "952"};
/// ODR_XL[2:0] for the accelerometer alone closest to each gyro rate (CTRL_REG6_XL): 10, 50, 119,
/// 238, 476, 952 Hz. Written alongside so the accelerometer is never left powered down.
inline constexpr std::array<std::uint8_t, 6> kOdrXlCode = {1, 2, 3, 4, 5, 6};

/// FS_XL[1:0] codes: 00 ±2 g, 01 ±16 g, 10 ±4 g, 11 ±8 g (CTRL_REG6_XL) and sensitivities
/// [mg/LSB] (Table 3), in menu order 2, 4, 8, 16 g.
inline constexpr std::array<const char*, 4> kAccelRangeNames = {"2", "4", "8", "16"};
inline constexpr std::array<std::uint8_t, 4> kAccelFsCode = {0, 2, 3, 1};
inline constexpr std::array<double, 4> kAccelMgPerLsb = {0.061, 0.122, 0.244, 0.732};

/// FS_G[1:0] codes: 00 245, 01 500, 11 2000 dps (10 is n.a., CTRL_REG1_G); sensitivities
/// [mdps/LSB] (Table 3).
inline constexpr std::array<const char*, 3> kGyroRangeNames = {"245", "500", "2000"};
inline constexpr std::array<std::uint8_t, 3> kGyroFsCode = {0, 1, 3};
inline constexpr std::array<double, 3> kGyroMdpsPerLsb = {8.75, 17.50, 70.0};

/// Magnetometer FS[1:0] = 0..3 for ±4/8/12/16 gauss (CTRL_REG2_M); sensitivities [mgauss/LSB]
/// (Table 3).
inline constexpr std::array<const char*, 4> kMagRangeNames = {"4", "8", "12", "16"};
inline constexpr std::array<double, 4> kMagMgaussPerLsb = {0.14, 0.29, 0.43, 0.58};

/// Magnetometer DO[2:0] = 0..7 (CTRL_REG1_M) [Hz].
inline constexpr std::array<double, 8> kMagOdrHz = {0.625, 1.25, 2.5, 5, 10, 20, 40, 80};
inline constexpr std::array<const char*, 8> kMagOdrNames = {"0.625", "1.25", "2.5", "5",
                                                            "10",    "20",   "40",  "80"};

inline constexpr double kTempLsbPerC = 16.0;  ///< Table 5 (TSDr)
inline constexpr double kTempOffsetC = 25.0;  ///< output 0 at 25 °C (Table 5, note)

}  // namespace imud::chips::lsm9ds1
