// The LSM6DSOX player over Lsm6dsxModel (tests/chip_models/): the user page as i2c-stub shows it.
#include "devices/chips/st/lsm6dsx_regs.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/kernel/players/played_imu.hpp"

namespace imud::kernel_tier {
namespace {

class Lsm6dsoxPlayer final : public PlayedImu {
public:
    models::RegisterModel& imu() override { return chip_; }
    std::uint8_t peek_imu(std::uint8_t reg) const override { return chip_.peek(reg); }
    models::RegisterModel* mag() override { return nullptr; }
    std::uint8_t peek_mag(std::uint8_t) const override { return 0; }
    std::uint8_t mag_address() const override { return 0; }
    std::uint8_t fuse_rom(std::uint8_t) override { return 0; }
    double odr_hz() const override {
        namespace sx = chips::lsm6dsx;
        return sx::odr_code_hz(chip_.peek(sx::kCtrl2G) >> 4);
    }

    void advance_one(TruthSample& s) override {
        chip_.advance(1.0 / odr_hz(), s.gyr, s.acc, s.temp_c);
        s.gyr_tol = 0.51 * chip_.gyro_lsb();
        s.acc_tol = 0.51 * chip_.accel_lsb();
        s.temp_tol = 0.51 / chips::lsm6dsx::kTempLsbPerC;
    }
    // The driver's burst over the outputs clears STATUS_REG's TDA, GDA and XLDA.
    void consumed() override {
        for (std::uint8_t r = chips::lsm6dsx::kOutTempL; r < chips::lsm6dsx::kOutXLA + 6; ++r)
            chip_.read(r);
    }

private:
    models::Lsm6dsxModel chip_{chips::lsm6dsx::kWhoAmILsm6dso};
};

}  // namespace

std::unique_ptr<PlayedImu> make_played_lsm6dsox() { return std::make_unique<Lsm6dsoxPlayer>(); }

}  // namespace imud::kernel_tier
