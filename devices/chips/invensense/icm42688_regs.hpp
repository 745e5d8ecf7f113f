// TDK InvenSense ICM-42688-P / ICM-42605 register map, bit fields and menus (ICM-42688-P
// datasheet DS-000347 rev 1.x, section 13-15; the kernel's drivers/iio/imu/inv_icm42600/
// inv_icm42600.h names the same registers for the whole ICM-426xx family), shared by the chip
// core (icm42688.cpp) and the register model the tests drive (tests/chip_models/).
//
// The ICM-42670-P is not in this family's map (its PWR_MGMT0 is at 0x1f, its configuration
// sits in MREG1..3 reached through BLK_SEL/MADDR/M_W, WHO_AM_I 0x67): it is not a variant here.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace imud::chips::icm426xx {

// --- User bank 0 (REG_BANK_SEL = 0) ---
inline constexpr std::uint8_t kDeviceConfig = 0x11;  ///< SOFT_RESET_CONFIG bit 0 (wait 1 ms)
inline constexpr std::uint8_t kDriveConfig = 0x13;
inline constexpr std::uint8_t kIntConfig = 0x14;   ///< INT1 MODE bit 2, DRIVE bit 1, POLARITY bit 0
inline constexpr std::uint8_t kFifoConfig = 0x16;  ///< FIFO_MODE[7:6]
inline constexpr std::uint8_t kTempData1 = 0x1d;   ///< TEMP_DATA1..GYRO_DATA_Z0: 0x1d..0x2a
inline constexpr std::uint8_t kAccelDataX1 = 0x1f;
inline constexpr std::uint8_t kGyroDataX1 = 0x25;
inline constexpr std::uint8_t kGyroDataZ0 = 0x2a;
inline constexpr std::uint8_t kTmstFsyncH = 0x2b;
inline constexpr std::uint8_t kIntStatus = 0x2d;   ///< cleared on read
inline constexpr std::uint8_t kFifoCountH = 0x2e;  ///< FIFO_COUNTH, FIFO_COUNTL (0x2f)
inline constexpr std::uint8_t kFifoCountL = 0x2f;
inline constexpr std::uint8_t kFifoData = 0x30;  ///< no address increment over it
inline constexpr std::uint8_t kIntStatus2 = 0x37;
inline constexpr std::uint8_t kIntStatus3 = 0x38;
inline constexpr std::uint8_t kSignalPathReset = 0x4b;
inline constexpr std::uint8_t kIntfConfig0 = 0x4c;
inline constexpr std::uint8_t kIntfConfig1 = 0x4d;
inline constexpr std::uint8_t kPwrMgmt0 = 0x4e;
inline constexpr std::uint8_t kGyroConfig0 = 0x4f;   ///< GYRO_FS_SEL[7:5] GYRO_ODR[3:0]
inline constexpr std::uint8_t kAccelConfig0 = 0x50;  ///< ACCEL_FS_SEL[7:5] ACCEL_ODR[3:0]
inline constexpr std::uint8_t kGyroConfig1 = 0x51;
inline constexpr std::uint8_t kGyroAccelConfig0 = 0x52;  ///< ACCEL_UI_FILT_BW[7:4] GYRO[3:0]
inline constexpr std::uint8_t kAccelConfig1 = 0x53;
inline constexpr std::uint8_t kTmstConfig = 0x54;
inline constexpr std::uint8_t kApexConfig0 = 0x56;
inline constexpr std::uint8_t kSmdConfig = 0x57;
inline constexpr std::uint8_t kFifoConfig1 = 0x5f;
inline constexpr std::uint8_t kFifoConfig2 = 0x60;  ///< watermark [7:0] (little-endian pair)
inline constexpr std::uint8_t kFifoConfig3 = 0x61;  ///< watermark [11:8]
inline constexpr std::uint8_t kFsyncConfig = 0x62;
inline constexpr std::uint8_t kIntConfig0 = 0x63;
inline constexpr std::uint8_t kIntConfig1 = 0x64;  ///< INT_ASYNC_RESET bit 4 (must be cleared)
inline constexpr std::uint8_t kIntSource0 = 0x65;
inline constexpr std::uint8_t kIntSource1 = 0x66;
inline constexpr std::uint8_t kIntSource3 = 0x68;
inline constexpr std::uint8_t kIntSource4 = 0x69;
inline constexpr std::uint8_t kFifoLostPkt0 = 0x6c;  ///< lost packets, little-endian pair
inline constexpr std::uint8_t kSelfTestConfig = 0x70;
inline constexpr std::uint8_t kWhoAmI = 0x75;
inline constexpr std::uint8_t kRegBankSel = 0x76;  ///< in every bank; BANK_SEL[2:0]

// --- User bank 1 ---
inline constexpr std::uint8_t kB1SensorConfig0 = 0x03;
inline constexpr std::uint8_t kB1GyroConfigStatic2 = 0x0b;  ///< GYRO_AAF_DIS bit 1, NF_DIS bit 0
inline constexpr std::uint8_t kB1GyroConfigStatic3 = 0x0c;
inline constexpr std::uint8_t kB1GyroConfigStatic4 = 0x0d;
inline constexpr std::uint8_t kB1GyroConfigStatic5 = 0x0e;
inline constexpr std::uint8_t kB1XgStData = 0x5f;  ///< XG/YG/ZG_ST_DATA: factory self-test codes
inline constexpr std::uint8_t kB1TmstVal0 = 0x62;  ///< 20-bit timestamp, little-endian
inline constexpr std::uint8_t kB1IntfConfig4 = 0x7a;
inline constexpr std::uint8_t kB1IntfConfig5 = 0x7b;
inline constexpr std::uint8_t kB1IntfConfig6 = 0x7c;
// --- User bank 2 ---
inline constexpr std::uint8_t kB2AccelConfigStatic2 = 0x03;
inline constexpr std::uint8_t kB2AccelConfigStatic3 = 0x04;
inline constexpr std::uint8_t kB2AccelConfigStatic4 = 0x05;
inline constexpr std::uint8_t kB2XaStData = 0x3b;  ///< XA/YA/ZA_ST_DATA
// --- User bank 4 ---
inline constexpr std::uint8_t kB4OffsetUser0 = 0x77;  ///< OFFSET_USER0..8: 0x77..0x7f

// --- Bits ---
inline constexpr std::uint8_t kSoftReset = 0x01;               ///< DEVICE_CONFIG
inline constexpr std::uint8_t kInt1PushPullActiveHigh = 0x03;  ///< INT_CONFIG, pulsed
inline constexpr std::uint8_t kFifoModeBypass = 0x00;
inline constexpr std::uint8_t kFifoModeStream = 0x40;      ///< stream-to-FIFO
inline constexpr std::uint8_t kFifoModeStopOnFull = 0x80;  ///< 10 and 11
inline constexpr std::uint8_t kFifoModeMask = 0xc0;
inline constexpr std::uint8_t kIntStatusResetDone = 0x10;
inline constexpr std::uint8_t kIntStatusDataRdy = 0x08;
inline constexpr std::uint8_t kIntStatusFifoThs = 0x04;
inline constexpr std::uint8_t kIntStatusFifoFull = 0x02;
inline constexpr std::uint8_t kFifoFlush = 0x02;          ///< SIGNAL_PATH_RESET, self-clearing
inline constexpr std::uint8_t kIntf0FifoCountRec = 0x40;  ///< count in records, not bytes
inline constexpr std::uint8_t kIntf0FifoCountBigEndian = 0x20;
inline constexpr std::uint8_t kIntf0SensorDataBigEndian = 0x10;
inline constexpr std::uint8_t kIntf0SifsSpiDisable = 0x02;  ///< UI_SIFS_CFG = 10
inline constexpr std::uint8_t kIntf0SifsI2cDisable = 0x03;  ///< UI_SIFS_CFG = 11
inline constexpr std::uint8_t kIntf0Reset = 0x30;           ///< big-endian data and count
inline constexpr std::uint8_t kPwrTempDis = 0x20;
inline constexpr std::uint8_t kPwrGyroLn = 0x0c;   ///< GYRO_MODE = 11
inline constexpr std::uint8_t kPwrAccelLn = 0x03;  ///< ACCEL_MODE = 11 (10: low power)
inline constexpr std::uint8_t kTmstRes16us = 0x08;
inline constexpr std::uint8_t kTmstDeltaEn = 0x04;
inline constexpr std::uint8_t kTmstEn = 0x01;
inline constexpr std::uint8_t kFifo1HiresEn = 0x10;
inline constexpr std::uint8_t kFifo1TempEn = 0x04;
inline constexpr std::uint8_t kFifo1GyroEn = 0x02;
inline constexpr std::uint8_t kFifo1AccelEn = 0x01;
inline constexpr std::uint8_t kIntConfig1AsyncReset = 0x10;
inline constexpr std::uint8_t kIntSrc0DrdyInt1 = 0x08;
inline constexpr std::uint8_t kIntSrc0FifoFullInt1 = 0x02;

// --- FIFO packets (datasheet 6.1 "FIFO packet structure") ---
inline constexpr std::uint8_t kHeaderMsg = 0x80;  ///< FIFO empty
inline constexpr std::uint8_t kHeaderAccel = 0x40;
inline constexpr std::uint8_t kHeaderGyro = 0x20;
inline constexpr std::uint8_t kHeader20 = 0x10;  ///< 20-byte high-resolution packet 4
inline constexpr std::uint8_t kHeaderTmstMask = 0x0c;
inline constexpr std::uint8_t kHeaderTmstOdr = 0x08;    ///< 10: ODR timestamp
inline constexpr std::uint8_t kHeaderTmstFsync = 0x0c;  ///< 11: FSYNC time
inline constexpr std::uint8_t kHeaderOdrAccel = 0x02;   ///< accel ODR differs from the last packet
inline constexpr std::uint8_t kHeaderOdrGyro = 0x01;
/// Packet 3: header, accel X/Y/Z, gyro X/Y/Z (int16), temperature (int8), timestamp (uint16).
inline constexpr std::size_t kPacket3Size = 16;
inline constexpr std::size_t kPacket1Size = 8;  ///< packets 1 and 2: one sensor + temperature
inline constexpr std::size_t kFifoBytes = 2048;
inline constexpr std::int16_t kDataInvalid = -32768;  ///< a sensor not (yet) producing

/// Temperature [°C]: data registers raw/132.48 + 25; the FIFO's 8-bit value raw/2.07 + 25.
inline constexpr double kTempRegLsbPerC = 132.48;
inline constexpr double kTempFifoLsbPerC = 2.07;
inline constexpr double kTempOffsetC = 25.0;

// --- Menus (menu order; the register field in the parallel arrays) ---
/// GYRO_ODR / ACCEL_ODR codes (low-noise mode): 3 = 8 kHz .. 6 = 1 kHz, 7 = 200 Hz ..
/// 11 = 12.5 Hz, 15 = 500 Hz. 1/2 (32/16 kHz, ICM-42688-P only) and the low-power rates are
/// left out.
inline constexpr std::array<const char*, 10> kOdrNames = {"12.5", "25",   "50",   "100",  "200",
                                                          "500",  "1000", "2000", "4000", "8000"};
inline constexpr std::array<double, 10> kOdrHz = {12.5, 25,   50,   100,  200,
                                                  500,  1000, 2000, 4000, 8000};
inline constexpr std::array<std::uint8_t, 10> kOdrCode = {11, 10, 9, 8, 7, 15, 6, 5, 4, 3};

/// GYRO_FS_SEL: 0 = ±2000 .. 7 = ±15.625 dps; sensitivity [LSB/dps] (datasheet table 1).
inline constexpr std::array<const char*, 8> kGyroRangeNames = {"15.625", "31.25", "62.5", "125",
                                                               "250",    "500",   "1000", "2000"};
inline constexpr std::array<std::uint8_t, 8> kGyroFsCode = {7, 6, 5, 4, 3, 2, 1, 0};
inline constexpr std::array<double, 8> kGyroLsbPerDps = {2097.2, 1048.6, 524.3, 262,
                                                         131,    65.5,   32.8,  16.4};
/// ACCEL_FS_SEL: 0 = ±16 .. 3 = ±2 g; sensitivity [LSB/g] (table 2).
inline constexpr std::array<const char*, 4> kAccelRangeNames = {"2", "4", "8", "16"};
inline constexpr std::array<std::uint8_t, 4> kAccelFsCode = {3, 2, 1, 0};
inline constexpr std::array<double, 4> kAccelLsbPerG = {16384, 8192, 4096, 2048};

/// UI filter bandwidth (GYRO_ACCEL_CONFIG0, both nibbles): code 0 = ODR/2, 1 = max(400 Hz,
/// ODR)/4 (reset), 2 = /5, 3 = /8, 4 = /10, 5 = /16, 6 = /20, 7 = /40. The menu names the divisor.
inline constexpr std::array<const char*, 8> kFilterNames = {"2",  "4",  "5",  "8",
                                                            "10", "16", "20", "40"};

/// Anti-alias filter (ICM-42688-P datasheet 5.2, "Anti-alias filter"): −3 dB bandwidth and its
/// DELT, DELTSQR, BITSHIFT, written to bank 1 GYRO_CONFIG_STATIC3..5 and bank 2
/// ACCEL_CONFIG_STATIC2..4. Reset: gyro 585 Hz (13, 170, 8), accel 1163 Hz (24, 576, 6).
struct AafRow {
    const char* name;  ///< menu value [Hz]
    std::uint8_t delt;
    std::uint16_t deltsqr;
    std::uint8_t bitshift;
};
inline constexpr std::array<AafRow, 24> kAafRows = {{
    {"42", 1, 1, 15},    {"84", 2, 4, 13},     {"126", 3, 9, 12},    {"170", 4, 16, 11},
    {"213", 5, 25, 10},  {"258", 6, 36, 10},   {"303", 7, 49, 9},    {"348", 8, 64, 9},
    {"394", 9, 81, 9},   {"441", 10, 100, 8},  {"488", 11, 122, 8},  {"536", 12, 144, 8},
    {"585", 13, 170, 8}, {"634", 14, 196, 7},  {"684", 15, 224, 7},  {"734", 16, 256, 7},
    {"785", 17, 288, 7}, {"837", 18, 324, 7},  {"890", 19, 360, 6},  {"943", 20, 400, 6},
    {"997", 21, 440, 6}, {"1051", 22, 488, 6}, {"1107", 23, 528, 6}, {"1163", 24, 576, 6},
}};
inline constexpr std::uint8_t kGyroStatic2Reset = 0xa0;
inline constexpr std::uint8_t kGyroAafDis = 0x02;   ///< GYRO_CONFIG_STATIC2 bit 1
inline constexpr std::uint8_t kAccelAafDis = 0x01;  ///< ACCEL_CONFIG_STATIC2 bit 0

/// Self-test (TDK's ICM-426xx self-test procedure): SELF_TEST_CONFIG EN_GX/GY/GZ (bits 0..2),
/// EN_AX/AY/AZ (bits 3..5), ACCEL_ST_POWER (bit 6, needed by the accelerometer's). The factory
/// response of an axis, in LSB at full-scale code fs, from its ST code (bank 1 XG..ZG_ST_DATA,
/// bank 2 XA..ZA_ST_DATA): 2620 / 2^(3 − fs) · 1.01^(code − 1). A response within (0.5, 1.5)
/// of it passes; with a code of 0 the absolute limits apply (gyro ≥ 60 dps, accel 50..1200 mg).
inline constexpr std::uint8_t kSelfTestGyroAll = 0x07;
inline constexpr std::uint8_t kSelfTestAccelAll = 0x38;
inline constexpr std::uint8_t kSelfTestAccelPower = 0x40;
inline double self_test_otp_lsb(unsigned fs_code, unsigned st_code) {
    double v = 2620.0;
    for (unsigned i = fs_code; i < 3; ++i) v /= 2;  // 2620 / 2^(3 − fs)
    for (unsigned i = 3; i < fs_code; ++i) v *= 2;
    double k = 1;
    for (unsigned i = 1; i < st_code; ++i) k *= 1.01;
    return v * k;
}

/// Full-scale code → sensitivity, for the model and the tests.
inline double gyro_lsb_per_dps(std::uint8_t fs_code) {
    for (std::size_t i = 0; i < kGyroFsCode.size(); ++i)
        if (kGyroFsCode[i] == fs_code) return kGyroLsbPerDps[i];
    return kGyroLsbPerDps[7];
}
inline double accel_lsb_per_g(std::uint8_t fs_code) {
    return kAccelLsbPerG[3 - (fs_code & 3)];  // codes 4..7 are reserved
}
/// ODR code → Hz (0 for reserved / low-power-only codes this map leaves out).
inline double odr_code_hz(std::uint8_t code) {
    switch (code) {
        case 1: return 32000;
        case 2: return 16000;
        case 12: return 6.25;
        case 13: return 3.125;
        case 14: return 1.5625;
        default: break;
    }
    for (std::size_t i = 0; i < kOdrCode.size(); ++i)
        if (kOdrCode[i] == code) return kOdrHz[i];
    return 0;
}

}  // namespace imud::chips::icm426xx
