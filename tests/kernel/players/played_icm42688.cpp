// The ICM-42688-P player over Icm42688Model (tests/chip_models/): bank 0 as i2c-stub shows it.
#include "devices/chips/invensense/icm42688_regs.hpp"
#include "devices/units.hpp"
#include "tests/chip_models/icm42688_model.hpp"
#include "tests/kernel/players/played_imu.hpp"

namespace imud::kernel_tier {
namespace {

class Icm42688Player final : public PlayedImu {
public:
    // i2c-stub is one flat file: the player mirrors bank 0 only (see Icm42688Bank0View).
    models::RegisterModel& imu() override { return view_; }
    std::uint8_t peek_imu(std::uint8_t reg) const override { return chip_.peek(0, reg); }
    models::RegisterModel* mag() override { return nullptr; }
    std::uint8_t peek_mag(std::uint8_t) const override { return 0; }
    std::uint8_t mag_address() const override { return 0; }
    std::uint8_t fuse_rom(std::uint8_t) override { return 0; }
    double odr_hz() const override { return chip_.odr_hz(); }

    void advance_one(TruthSample& s) override {
        chip_.advance(1.0 / chip_.odr_hz(), s.gyr, s.acc, s.temp_c);
        // Rounding to the nearest LSB leaves half an LSB; a little more for the driver's maths.
        s.gyr_tol = 0.51 * chip_.gyro_lsb();
        s.acc_tol = 0.51 * chip_.accel_lsb();
        s.temp_tol = 0.51 / chips::icm426xx::kTempRegLsbPerC;
    }
    // The driver's INT_STATUS read clears DATA_RDY on the chip.
    void consumed() override { view_.read(chips::icm426xx::kIntStatus); }

private:
    models::Icm42688Model chip_;
    models::Icm42688Bank0View view_{chip_};
};

}  // namespace

std::unique_ptr<PlayedImu> make_played_icm42688() { return std::make_unique<Icm42688Player>(); }

}  // namespace imud::kernel_tier
