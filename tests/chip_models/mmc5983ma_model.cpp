// MMC5983MA register model; see mmc5983ma_model.hpp.
#include "tests/chip_models/mmc5983ma_model.hpp"

#include "devices/chips/mag/mmc5983ma.hpp"

namespace imud::models {

namespace mm = chips::mmc5983ma;

void Mmc5983maModel::reset() {
    regs_.fill(0);
    regs_[mm::kStatus] = mm::kOtpReadDone;
    phase_s_ = 0;
}

double Mmc5983maModel::odr_hz() const {
    const std::uint8_t c2 = regs_[mm::kControl2];
    return (c2 & mm::kCmmEn) ? mm::kCmFreqHz[c2 & 7] : 0;
}

std::uint8_t Mmc5983maModel::read(std::uint8_t reg) {
    reg &= 0x3f;
    if (reg == mm::kProductId) return product_id;
    if (reg >= mm::kControl0 && reg <= mm::kControl3) return 0;  // write-only
    return regs_[reg];
}

void Mmc5983maModel::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x3f;
    if (reg == mm::kStatus) {  // writing 1 clears a done bit
        regs_[reg] &= static_cast<std::uint8_t>(~(value & (mm::kMeasMDone | mm::kMeasTDone)));
        return;
    }
    if (reg < mm::kControl0 || reg > mm::kControl3) return;  // outputs and id: read-only
    if (reg == mm::kControl1 && (value & mm::kSwRst)) {
        reset();
        return;
    }
    if (reg == mm::kControl0) {
        if (value & mm::kSet) ++set_pulses;
        if (value & mm::kReset) ++reset_pulses;
        if (value & mm::kTmM) measure(last_field_);
        if (value & mm::kTmT) {
            regs_[mm::kTout] =
                static_cast<std::uint8_t>(std::clamp(std::round((temp_c + 75) / 0.8), 0.0, 255.0));
            regs_[mm::kStatus] |= mm::kMeasTDone;
        }
        value &= mm::kAutoSrEn;  // the action bits clear themselves
    }
    regs_[reg] = value;
}

void Mmc5983maModel::measure(const Vec3d& field) {
    std::uint8_t xyz2 = 0;
    const int shift[3] = {6, 4, 2};
    for (std::size_t i = 0; i < 3; ++i) {
        const double c = std::clamp(std::round(field[i] / kLsbUt) + mm::kZeroOffset, 0.0, 262143.0);
        const auto u = static_cast<std::uint32_t>(c);
        regs_[2 * i] = static_cast<std::uint8_t>(u >> 10);
        regs_[2 * i + 1] = static_cast<std::uint8_t>((u >> 2) & 0xff);
        xyz2 = static_cast<std::uint8_t>(xyz2 | ((u & 3) << shift[i]));
    }
    regs_[mm::kXyzOut2] = xyz2;
    regs_[mm::kStatus] |= mm::kMeasMDone;
    ++readings_produced;
}

void Mmc5983maModel::advance(double dt_s, const Vec3d& field) {
    last_field_ = field;
    const double hz = odr_hz();
    if (hz <= 0) {
        phase_s_ = 0;
        return;
    }
    phase_s_ += dt_s;
    while (phase_s_ + 1e-9 >= 1.0 / hz) {
        phase_s_ -= 1.0 / hz;
        if (regs_[mm::kControl0] & mm::kAutoSrEn) ++set_pulses;
        measure(field);
    }
}

}  // namespace imud::models
