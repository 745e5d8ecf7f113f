// ST LSM6DSO / LSM6DSOX / ISM330DHCX register map, bit fields and menus (datasheets DS12140
// LSM6DSO, DS13083 LSM6DSOX, DS13012 ISM330DHCX; the kernel's drivers/iio/imu/st_lsm6dsx/
// names the same registers), shared by the chip core (lsm6dsx.cpp) and the register model
// (tests/chip_models/lsm6dsx_model.cpp). The three share this map; the ISM330DHCX adds the
// ±4000 dps range (CTRL2_G FS_4000) and calls CTRL9_XL bit 1 DEVICE_CONF (set it to 1) where
// the LSM6DSO/DSOX have I3C_disable.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace imud::chips::lsm6dsx {

inline constexpr std::uint8_t kAddrLow = 0x6a;        ///< SDO/SA0 low
inline constexpr std::uint8_t kAddrHigh = 0x6b;       ///< SDO/SA0 high
inline constexpr std::uint8_t kWhoAmILsm6dso = 0x6c;  ///< LSM6DSO and LSM6DSOX alike
inline constexpr std::uint8_t kWhoAmIIsm330dhcx = 0x6b;

inline constexpr std::uint8_t kFuncCfgAccess = 0x01;  ///< FUNC_CFG_ACCESS bit 7, SHUB_REG bit 6
inline constexpr std::uint8_t kPinCtrl = 0x02;
inline constexpr std::uint8_t kFifoCtrl1 = 0x07;  ///< WTM[7:0]
inline constexpr std::uint8_t kFifoCtrl2 = 0x08;  ///< STOP_ON_WTM bit 7 ... WTM8 bit 0
inline constexpr std::uint8_t kFifoCtrl3 = 0x09;  ///< BDR_GY[7:4] BDR_XL[3:0]
inline constexpr std::uint8_t kFifoCtrl4 = 0x0a;  ///< DEC_TS_BATCH[7:6] ODR_T_BATCH[5:4] MODE[2:0]
inline constexpr std::uint8_t kInt1Ctrl = 0x0d;
inline constexpr std::uint8_t kInt2Ctrl = 0x0e;
inline constexpr std::uint8_t kWhoAmI = 0x0f;
inline constexpr std::uint8_t kCtrl1Xl = 0x10;  ///< ODR_XL[7:4] FS_XL[3:2] LPF2_XL_EN bit 1
inline constexpr std::uint8_t kCtrl2G = 0x11;   ///< ODR_G[7:4] FS_G[3:2] FS_125 bit 1 FS_4000 b0
inline constexpr std::uint8_t kCtrl3C = 0x12;   ///< BOOT BDU H_LACTIVE PP_OD SIM IF_INC - SW_RESET
inline constexpr std::uint8_t kCtrl4C = 0x13;   ///< I2C_disable bit 2
inline constexpr std::uint8_t kCtrl5C = 0x14;
inline constexpr std::uint8_t kCtrl6C = 0x15;
inline constexpr std::uint8_t kCtrl7G = 0x16;
inline constexpr std::uint8_t kCtrl8Xl = 0x17;
inline constexpr std::uint8_t kCtrl9Xl = 0x18;      ///< reset 0xe0; bit 1 I3C_disable / DEVICE_CONF
inline constexpr std::uint8_t kCtrl10C = 0x19;      ///< TIMESTAMP_EN bit 5
inline constexpr std::uint8_t kStatusReg = 0x1e;    ///< TDA bit 2, GDA bit 1, XLDA bit 0
inline constexpr std::uint8_t kOutTempL = 0x20;     ///< 256 LSB/°C, 0 at 25 °C
inline constexpr std::uint8_t kOutXLG = 0x22;       ///< OUTX_L_G .. OUTZ_H_G (0x27)
inline constexpr std::uint8_t kOutXLA = 0x28;       ///< OUTX_L_A .. OUTZ_H_A (0x2d)
inline constexpr std::uint8_t kFifoStatus1 = 0x3a;  ///< DIFF_FIFO[7:0]
inline constexpr std::uint8_t kFifoStatus2 = 0x3b;  ///< WTM_IA OVR_IA FULL_IA CNT_BDR OVR_LATCHED
inline constexpr std::uint8_t kTimestamp0 = 0x40;   ///< 32 bits, 25 µs
inline constexpr std::uint8_t kFifoDataOutTag = 0x78;  ///< TAG, then X_L .. Z_H (0x79..0x7e)
inline constexpr std::uint8_t kFifoDataOutZH = 0x7e;

inline constexpr std::uint8_t kCtrl3Boot = 0x80;
inline constexpr std::uint8_t kCtrl3Bdu = 0x40;
inline constexpr std::uint8_t kCtrl3IfInc = 0x04;
inline constexpr std::uint8_t kCtrl3SwReset = 0x01;
inline constexpr std::uint8_t kCtrl3Reset = 0x04;
inline constexpr std::uint8_t kCtrl4I2cDisable = 0x04;
inline constexpr std::uint8_t kCtrl9Reset = 0xe0;
inline constexpr std::uint8_t kCtrl9Bit1 = 0x02;  ///< I3C_disable (DSO/DSOX), DEVICE_CONF (DHCX)
inline constexpr std::uint8_t kInt1DrdyXl = 0x01;
inline constexpr std::uint8_t kInt1DrdyG = 0x02;
inline constexpr std::uint8_t kStatusTda = 0x04;
inline constexpr std::uint8_t kStatusGda = 0x02;
inline constexpr std::uint8_t kStatusXlda = 0x01;
inline constexpr std::uint8_t kFifoModeBypass = 0x00;
inline constexpr std::uint8_t kFifoModeFifo = 0x01;
inline constexpr std::uint8_t kFifoModeContinuous = 0x06;
inline constexpr std::uint8_t kFifoModeMask = 0x07;
inline constexpr std::uint8_t kOdrTBatch12_5 = 0x20;  ///< ODR_T_BATCH = 10: 12.5 Hz
inline constexpr std::uint8_t kStatus2WtmIa = 0x80;
inline constexpr std::uint8_t kStatus2OvrIa = 0x40;
inline constexpr std::uint8_t kStatus2FullIa = 0x20;
inline constexpr std::uint8_t kStatus2OvrLatched = 0x08;
inline constexpr std::uint8_t kStatus2DiffMask = 0x03;  ///< DIFF_FIFO[9:8]

/// FIFO words: a tag byte (TAG_SENSOR[7:3], TAG_CNT[2:1], TAG_PARITY[0]) and 6 data bytes.
inline constexpr std::size_t kWordSize = 7;
inline constexpr std::size_t kFifoWords = 512;   ///< 3 kbytes of data
inline constexpr std::uint8_t kTagGyro = 0x01;   ///< gyroscope, not compressed
inline constexpr std::uint8_t kTagAccel = 0x02;  ///< accelerometer, not compressed
inline constexpr std::uint8_t kTagTemp = 0x03;
inline constexpr std::uint8_t kTagTimestamp = 0x04;
inline constexpr std::uint8_t kTagCfgChange = 0x05;
inline constexpr int kTagShift = 3;

// --- Sensor hub (the chip's I2C master on SDx/SCx; DS13083 / DS12140 §9, AN5272) ---
/// FUNC_CFG_ACCESS values: SHUB_REG_ACCESS (bit 6) selects the sensor-hub page, 0 the user page.
inline constexpr std::uint8_t kPageUser = 0x00;
inline constexpr std::uint8_t kPageShub = 0x40;
inline constexpr std::uint8_t kPageEmbedded = 0x80;
/// STATUS_MASTER_MAINPAGE: STATUS_MASTER mirrored in the user page.
inline constexpr std::uint8_t kStatusMasterMainpage = 0x39;
/// Sensor-hub page registers.
inline constexpr std::uint8_t kSensorHub1 = 0x02;  ///< SENSOR_HUB_1 .. _18 (0x13)
inline constexpr std::size_t kSensorHubRegs = 18;
inline constexpr std::uint8_t kMasterConfig = 0x14;
inline constexpr std::uint8_t kSlv0Add = 0x15;  ///< SLAVE0[7:1], RW_0 bit 0 (1 = read)
inline constexpr std::uint8_t kSlv0Subadd = 0x16;
inline constexpr std::uint8_t kSlv0Config =
    0x17;                                       ///< SHUB_ODR[7:6] BATCH_EXT_SENS_0_EN b3 NUMOP[2:0]
inline constexpr std::uint8_t kSlv1Add = 0x18;  ///< SLV1..3: ADD, SUBADD, CONFIG each 3 apart
inline constexpr std::uint8_t kDatawriteSlv0 = 0x21;
inline constexpr std::uint8_t kStatusMaster = 0x22;
/// MASTER_CONFIG bits.
inline constexpr std::uint8_t kMcRstMasterRegs = 0x80;
inline constexpr std::uint8_t kMcWriteOnce = 0x40;
inline constexpr std::uint8_t kMcStartConfig = 0x20;
inline constexpr std::uint8_t kMcPassThrough = 0x10;
inline constexpr std::uint8_t kMcShubPuEn = 0x08;
inline constexpr std::uint8_t kMcMasterOn = 0x04;
inline constexpr std::uint8_t kMcAuxSensOnMask = 0x03;  ///< external sensors − 1 (SLV0..SLV3)
/// SLVx_CONFIG bits.
inline constexpr std::uint8_t kSlvNumopMask = 0x07;
inline constexpr std::uint8_t kSlvBatch = 0x08;
inline constexpr int kShubOdrShift = 6;  ///< SHUB_ODR (SLV0_CONFIG only): 104, 52, 26, 12.5 Hz
inline constexpr std::array<double, 4> kShubOdrHz = {104, 52, 26, 12.5};
/// STATUS_MASTER bits.
inline constexpr std::uint8_t kSmEndop = 0x01;
inline constexpr std::uint8_t kSmSlave0Nack = 0x08;  ///< SLAVE1..3_NACK: bits 4..6
inline constexpr std::uint8_t kSmWrOnceDone = 0x80;
/// FIFO tags of the sensor hub: slave 0..3 data, and a NACK on a batched slave.
inline constexpr std::uint8_t kTagShubSlave0 = 0x0e;
inline constexpr std::uint8_t kTagShubNack = 0x19;

inline constexpr double kTempLsbPerC = 256.0;
inline constexpr double kTempOffsetC = 25.0;

// --- Menus ---
/// ODR_XL / ODR_G and BDR_XL / BDR_GY codes 1..10 (12.5 Hz .. 6.66 kHz); 0 is power-down / not
/// batched. The accelerometer's 1.6 Hz low-power code (11) is left out.
inline constexpr std::array<const char*, 10> kOdrNames = {"12.5", "26",  "52",   "104",  "208",
                                                          "416",  "833", "1660", "3330", "6660"};
inline constexpr std::array<double, 10> kOdrHz = {12.5, 26,  52,   104,  208,
                                                  416,  833, 1660, 3330, 6660};

/// FS_XL codes 00 ±2, 10 ±4, 11 ±8, 01 ±16 g; sensitivity [mg/LSB] (table 2 of the datasheets).
inline constexpr std::array<const char*, 4> kAccelRangeNames = {"2", "4", "8", "16"};
inline constexpr std::array<std::uint8_t, 4> kAccelFsCode = {0, 2, 3, 1};
inline constexpr std::array<double, 4> kAccelMgPerLsb = {0.061, 0.122, 0.244, 0.488};

/// CTRL2_G bits 3..0 per range: FS_G[3:2] 00 250, 01 500, 10 1000, 11 2000 dps; FS_125 (bit 1)
/// ±125; FS_4000 (bit 0, ISM330DHCX) ±4000. Sensitivity [mdps/LSB].
inline constexpr std::array<const char*, 6> kGyroRangeNames = {"125",  "250",  "500",
                                                               "1000", "2000", "4000"};
inline constexpr std::array<std::uint8_t, 6> kGyroFsBits = {0x02, 0x00, 0x04, 0x08, 0x0c, 0x01};
inline constexpr std::array<double, 6> kGyroMdpsPerLsb = {4.375, 8.75, 17.5, 35, 70, 140};

/// Rate of an ODR/BDR code [Hz], 0 for off; the accelerometer's 1.6 Hz code 11 included.
inline double odr_code_hz(unsigned code) {
    if (code >= 1 && code <= 10) return kOdrHz[code - 1];
    return code == 11 ? 1.6 : 0;
}
/// Sensitivity of CTRL1_XL's FS_XL [mg/LSB] and CTRL2_G's bits 3..0 [mdps/LSB].
inline double accel_mg_per_lsb(std::uint8_t ctrl1) {
    static constexpr double mg[4] = {0.061, 0.488, 0.122, 0.244};
    return mg[(ctrl1 >> 2) & 3];
}
inline double gyro_mdps_per_lsb(std::uint8_t ctrl2) {
    if (ctrl2 & 0x01) return 140;    // FS_4000
    if (ctrl2 & 0x02) return 4.375;  // FS_125
    static constexpr double mdps[4] = {8.75, 17.5, 35, 70};
    return mdps[(ctrl2 >> 2) & 3];
}

}  // namespace imud::chips::lsm6dsx
