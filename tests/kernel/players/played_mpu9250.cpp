// The MPU-9250 + AK8963 player over the register models of tests/chip_models/ (Mpu9250Model:
// the MPU die with the AK8963 wired to its aux bus).
#include <algorithm>

#include "devices/units.hpp"
#include "tests/chip_models/invensense_mpu_model.hpp"
#include "tests/kernel/players/played_imu.hpp"

namespace imud::kernel_tier {
namespace {
// RM-MPU-9250A-00 §4.6/4.7 and PS §3.1/3.2: sensitivity per FS_SEL code.
constexpr double kGyroLsbPerDps[] = {131.0, 65.5, 32.8, 16.4};
constexpr double kAccelLsbPerG[] = {16384.0, 8192.0, 4096.0, 2048.0};
constexpr double kTempLsbPerC = 333.87;  // PS §3.4.2
constexpr std::uint8_t kGyroConfig = 0x1b, kAccelConfig = 0x1c, kAkCntl1 = 0x0a;
constexpr std::uint8_t kIntStatus = 0x3a, kAkSt1 = 0x02, kAkSt2 = 0x09;

class Mpu9250Player final : public PlayedImu {
public:
    Mpu9250Player() {
        // i2c-stub cannot tell the player when the driver polls PWR_MGMT_1, so the reset is
        // over at once (the driver waits its 100 ms anyway).
        chip_.mpu.reset_busy_reads = 0;
    }
    models::RegisterModel& imu() override { return chip_.mpu; }
    std::uint8_t peek_imu(std::uint8_t reg) const override { return chip_.mpu.peek(reg); }
    // The AK8963 as i2c-stub presents it: always at 0x0c, bypass open or not.
    models::RegisterModel* mag() override { return &chip_.ak; }
    std::uint8_t peek_mag(std::uint8_t reg) const override { return chip_.ak.peek(reg); }
    std::uint8_t mag_address() const override { return models::Ak8963Model::kAddress; }
    double odr_hz() const override { return chip_.mpu.odr_hz(); }

    void advance_one(TruthSample& s) override {
        chip_.mpu.advance(1.0 / chip_.mpu.odr_hz(), s.gyr, s.acc, s.mag, s.temp_c);
        const auto fs = [&](std::uint8_t reg) { return (chip_.mpu.peek(reg) >> 3) & 3; };
        // Rounding to the nearest LSB leaves half an LSB; a little more for the driver's maths.
        s.gyr_tol = 0.51 * kDegToRad / kGyroLsbPerDps[fs(kGyroConfig)];
        s.acc_tol = 0.51 * kStandardGravity / kAccelLsbPerG[fs(kAccelConfig)];
        s.temp_tol = 0.51 / kTempLsbPerC;
        const double ut_per_lsb = (chip_.ak.peek(kAkCntl1) & 0x10) ? 0.15 : 0.6;
        double adj = 0;
        for (std::size_t i = 0; i < 3; ++i) adj = std::max(adj, chip_.ak.adjustment(i));
        s.mag_tol = 0.51 * ut_per_lsb * adj;
    }

    void consumed() override {
        chip_.mpu.read(kIntStatus);
        for (std::uint8_t r = kAkSt1; r <= kAkSt2; ++r) chip_.ak.read(r);
    }

    std::uint8_t fuse_rom(std::uint8_t reg) {
        const std::uint8_t mode = chip_.ak.peek(kAkCntl1);
        chip_.ak.write(kAkCntl1, 0x00);
        chip_.ak.write(kAkCntl1, 0x0f);
        const std::uint8_t v = chip_.ak.read(reg);
        chip_.ak.write(kAkCntl1, 0x00);
        chip_.ak.write(kAkCntl1, mode);
        return v;
    }

private:
    models::Mpu9250Model chip_;
};
}  // namespace

std::unique_ptr<PlayedImu> make_played_mpu9250() { return std::make_unique<Mpu9250Player>(); }

}  // namespace imud::kernel_tier
