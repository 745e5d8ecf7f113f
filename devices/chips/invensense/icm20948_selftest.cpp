// Icm20948::self_test: AN-MPU-6500A-02's method (inv_selftest.hpp), which DS-000189 follows,
// with the ICM-20948's registers: the self-test force in bank 2 (GYRO_CONFIG_2 XYZGYRO_CTEN,
// ACCEL_CONFIG_2 AX/AY/AZ_ST_EN_REG) and the factory codes in bank 1 (SELF_TEST_X/Y/Z_GYRO
// 0x02-0x04, SELF_TEST_X/Y/Z_ACCEL 0x0e-0x10).
#include "devices/chips/invensense/icm20948.hpp"
#include "devices/chips/invensense/inv_selftest.hpp"

namespace imud::chips::inv {

namespace {

constexpr std::uint8_t kIcmStIntStatus1 = 0x1a;  // bank 0: RAW_DATA_0_RDY_INT in bit 0
constexpr std::uint8_t kIcmStAccelXoutH = 0x2d;  // bank 0: accel 6, gyro 6
constexpr std::uint8_t kIcmStFifoEn2 = 0x67;     // bank 0
constexpr std::uint8_t kIcmStGyroSmplrtDiv = 0x00, kIcmStGyroConfig1 = 0x01,
                       kIcmStGyroConfig2 = 0x02;  // bank 2
constexpr std::uint8_t kIcmStAccelSmplrtDiv2 = 0x11, kIcmStAccelConfig = 0x14,
                       kIcmStAccelConfig2 = 0x15;                        // bank 2
constexpr std::uint8_t kIcmStGyroCodes = 0x02, kIcmStAccelCodes = 0x0e;  // bank 1
constexpr std::uint8_t kIcmStGyroForce = 0x38;   // XGYRO_CTEN | YGYRO_CTEN | ZGYRO_CTEN
constexpr std::uint8_t kIcmStAccelForce = 0x1c;  // AX_ST_EN_REG | AY_ | AZ_
// GYRO_CONFIG_1 / ACCEL_CONFIG: DLPFCFG 2 (gyro 120 Hz), FS_SEL 0 (±250 dps / ±2 g), FCHOICE.
constexpr std::uint8_t kIcmStConfig = (2 << 3) | 0x01;
constexpr int kIcmStSamples = 200;
constexpr std::chrono::milliseconds kIcmStSettle{20};

}  // namespace

bool Icm20948::st_read(std::array<std::int16_t, 6>& v) {
    if (!(rd({0, kIcmStIntStatus1}) & 0x01)) return false;
    std::uint8_t d[12] = {};
    rd_block({0, kIcmStAccelXoutH}, d, false);
    for (std::size_t i = 0; i < 6; ++i) v[i] = be_i16(&d[2 * i]);  // accel x y z, gyro x y z
    return true;
}

SelfTestResult Icm20948::self_test() {
    const std::string who = bus_->name() + ": icm20948";
    const auto sleep = timing_.sleep;
    auto average = [&] {
        return inv_st_average([this](auto& v) { return st_read(v); }, sleep, kIcmStSamples, who);
    };
    auto restore = [&] {
        wr({2, kIcmStGyroConfig2}, 0);
        wr({2, kIcmStAccelConfig2}, 0);
        write_config();
        if (use_fifo_) reset_fifo();
    };
    try {
        wr({0, kIcmStFifoEn2}, 0);  // nothing piles up meanwhile; reset_fifo restarts it
        wr({2, kIcmStGyroSmplrtDiv}, 0);
        wr({2, kIcmStAccelSmplrtDiv2}, 0);
        wr({2, kIcmStGyroConfig1}, kIcmStConfig);
        wr({2, kIcmStAccelConfig}, kIcmStConfig);
        sleep(kIcmStSettle);
        const InvStMeans off = average();
        wr({2, kIcmStGyroConfig2}, kIcmStGyroForce);
        wr({2, kIcmStAccelConfig2}, kIcmStAccelForce);
        sleep(kIcmStSettle);
        const InvStMeans on = average();
        wr({2, kIcmStGyroConfig2}, 0);
        wr({2, kIcmStAccelConfig2}, 0);
        sleep(kIcmStSettle);
        std::array<std::uint8_t, 3> gcode{}, acode{};
        rd_block({1, kIcmStGyroCodes}, gcode, false);
        rd_block({1, kIcmStAccelCodes}, acode, false);
        restore();
        SelfTestResult r = inv_self_test_result("icm20948", off, on, acode, gcode);
        r.method += " (ICM-20948: bank-1 codes, bank-2 force)";
        return r;
    } catch (const DeviceError&) {
        restore();
        throw;
    }
}

}  // namespace imud::chips::inv
