// The BNO055 player over Bno055Model (tests/chip_models/): page 0 as i2c-stub shows it. The
// stub is copied every few milliseconds, later than the chip would react, so the model's
// mode-switching times are not enforced here (the chips_tests check them).
#include <cmath>

#include "devices/chips/bosch/bno055_regs.hpp"
#include "tests/chip_models/bno055_model.hpp"
#include "tests/kernel/players/played_imu.hpp"

namespace imud::kernel_tier {
namespace {

namespace b = chips::bno055;

class Bno055Player final : public PlayedImu {
public:
    Bno055Player() { chip_.enforce_timing = false; }

    models::RegisterModel& imu() override { return chip_; }
    std::uint8_t peek_imu(std::uint8_t reg) const override { return chip_.peek(reg); }
    models::RegisterModel* mag() override { return nullptr; }  // inside the chip, same registers
    std::uint8_t peek_mag(std::uint8_t) const override { return 0; }
    std::uint8_t mag_address() const override { return 0; }
    std::uint8_t fuse_rom(std::uint8_t) override { return 0; }
    // In CONFIG mode the sensors are off; in any other the data registers run at 100 Hz.
    double odr_hz() const override { return chip_.mode() == b::kModeConfig ? 0 : b::kOdrHz; }

    void advance_one(TruthSample& s) override {
        chip_.set_readings(s.acc, s.gyr, s.mag, s.temp_c, {1, 0, 0, 0});
        const bool rps = chip_.peek(b::kUnitSel) & 0x02;
        s.gyr_tol = 0.51 / (rps ? b::kGyrLsbPerRps : 16.0 * 180.0 / M_PI);
        s.acc_tol = 0.51 / b::kAccLsbPerMs2;
        s.mag_tol = 0.51 / b::kMagLsbPerUt;
        s.temp_tol = 0.51;  // TEMP is whole degrees
    }
    void consumed() override {}  // no status bit clears on a read

private:
    models::Bno055Model chip_;
};

}  // namespace

std::unique_ptr<PlayedImu> make_played_bno055() { return std::make_unique<Bno055Player>(); }

}  // namespace imud::kernel_tier
