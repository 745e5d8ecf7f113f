// InvMpuCore::self_test: the MPU-6500 / MPU-9250 procedure of AN-MPU-6500A-02 (inv_selftest.hpp).
#include "devices/chips/invensense/inv_mpu_core.hpp"
#include "devices/chips/invensense/inv_mpu_regs.hpp"
#include "devices/chips/invensense/inv_selftest.hpp"

namespace imud::chips::inv {

constexpr int kMpuStSamples = 200;  // per mean, as the app note takes
constexpr std::chrono::milliseconds kMpuStSettle{20};
constexpr std::uint8_t kMpuStDlpf92Hz = 2;  // CONFIG and ACCEL_CONFIG2: 92 Hz, 1 kHz rate

bool InvMpuCore::st_read(std::array<std::int16_t, 6>& v) {
    if (!(bus_->read_u8(mpu::kIntStatus) & mpu::kIntStatusDataRdy)) return false;
    std::array<std::uint8_t, 14> d{};
    bus_->read(mpu::kAccelXoutH, d);
    for (std::size_t i = 0; i < 3; ++i) {
        v[i] = be_i16(&d[2 * i]);
        v[3 + i] = be_i16(&d[8 + 2 * i]);
    }
    return true;
}

SelfTestResult InvMpuCore::self_test() {
    if (hw_->variant == InvMpuVariant::mpu6050)
        throw DeviceError(std::string(hw_->name) +
                          ": no chip self-test in imud (the MPU-6050's 5-bit factory trim "
                          "differs from the MPU-6500's)");
    const std::string who = bus_->name() + ": " + hw_->name;
    const auto sleep = timing_.sleep;
    auto average = [&] {
        return inv_st_average([this](auto& v) { return st_read(v); }, sleep, kMpuStSamples, who);
    };
    try {
        bus_->write_u8(mpu::kFifoEn, 0x00);  // nothing piles up meanwhile; reset_fifo restarts it
        bus_->write_u8(mpu::kSmplrtDiv, 0);
        bus_->write_u8(mpu::kConfig, kMpuStDlpf92Hz);
        bus_->write_u8(mpu::kAccelConfig2, kMpuStDlpf92Hz);
        bus_->write_u8(mpu::kGyroConfig, 0);   // ±250 dps
        bus_->write_u8(mpu::kAccelConfig, 0);  // ±2 g
        sleep(kMpuStSettle);
        const InvStMeans off = average();
        bus_->write_u8(mpu::kGyroConfig, mpu::kSelfTestXyz);
        bus_->write_u8(mpu::kAccelConfig, mpu::kSelfTestXyz);
        sleep(kMpuStSettle);
        const InvStMeans on = average();
        bus_->write_u8(mpu::kGyroConfig, 0);
        bus_->write_u8(mpu::kAccelConfig, 0);
        sleep(kMpuStSettle);
        std::array<std::uint8_t, 3> gcode{}, acode{};
        bus_->read(mpu::kSelfTestXGyro, gcode);
        bus_->read(mpu::kSelfTestXAccel, acode);
        write_config();
        if (use_fifo_) reset_fifo();
        return inv_self_test_result(hw_->name, off, on, acode, gcode);
    } catch (const DeviceError&) {
        write_config();  // no data: leave the chip as the user configured it
        if (use_fifo_) reset_fifo();
        throw;
    }
}

}  // namespace imud::chips::inv
