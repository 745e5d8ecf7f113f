// LIS3MDL and LIS2MDL register models; see st_mag_models.hpp.
#include "tests/chip_models/st_mag_models.hpp"

#include "devices/chips/mag/lis2mdl.hpp"
#include "devices/chips/mag/lis3mdl.hpp"

namespace imud::models {

namespace l3 = chips::lis3mdl;
namespace l2 = chips::lis2mdl;

namespace {
constexpr double kStMagEps = 1e-9;
constexpr double kFastOdrHz[4] = {1000, 560, 300, 155};  // FAST_ODR by OM (CTRL_REG1)
}  // namespace

// --- LIS3MDL ---

void Lis3mdlModel::reset() {
    regs_.fill(0);
    regs_[l3::kCtrlReg1] = l3::kCtrl1Reset;
    regs_[l3::kCtrlReg3] = l3::kCtrl3Reset;
    regs_[l3::kIntCfg] = l3::kIntCfgReset;
    phase_s_ = 0;
}

double Lis3mdlModel::odr_hz() const {
    const std::uint8_t c1 = regs_[l3::kCtrlReg1];
    if (c1 & 0x02) return kFastOdrHz[(c1 >> 5) & 3];
    return l3::kOdrHz[(c1 >> 2) & 7];
}
double Lis3mdlModel::lsb_ut() const {
    return 100.0 / l3::kLsbPerGauss[(regs_[l3::kCtrlReg2] >> 5) & 3];
}

std::uint8_t Lis3mdlModel::read(std::uint8_t reg) {
    reg &= 0x7f;
    if (reg == l3::kWhoAmI) return who_am_i;
    const std::uint8_t v = regs_[reg];
    if (reg == l3::kOutXL + 5) regs_[l3::kStatusReg] = 0;  // the set has been read
    return v;
}

void Lis3mdlModel::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    if (reg == l3::kWhoAmI || (reg >= l3::kStatusReg && reg <= l3::kTempOutL + 1) || reg == 0x31)
        return;  // read-only
    if (reg == l3::kCtrlReg2) {
        if (value & l3::kSoftRst) {
            reset();
            return;
        }
        value &= static_cast<std::uint8_t>(~l3::kReboot);  // the reboot is done at once
    }
    regs_[reg] = value;
}

void Lis3mdlModel::measure(const Vec3d& field) {
    const double lsb = lsb_ut();
    for (std::size_t i = 0; i < 3; ++i)
        put_le16(&regs_[l3::kOutXL + 2 * i], quantize(field[i], 1.0 / lsb, -32767, 32767));
    if (regs_[l3::kCtrlReg1] & 0x80) put_le16(&regs_[l3::kTempOutL], quantize(temp_c_ - 25, 8.0));
    if (regs_[l3::kStatusReg] & l3::kStatusZyxda) regs_[l3::kStatusReg] |= 0xf0;  // overrun
    regs_[l3::kStatusReg] |= 0x0f;
    ++readings_produced;
}

void Lis3mdlModel::advance(double dt_s, const Vec3d& field) {
    const std::uint8_t md = regs_[l3::kCtrlReg3] & 0x03;
    if (md == 0x01) {  // single conversion, then power-down
        measure(field);
        regs_[l3::kCtrlReg3] |= 0x03;
        return;
    }
    if (md != 0x00) {
        phase_s_ = 0;
        return;
    }
    const double period = 1.0 / odr_hz();
    phase_s_ += dt_s;
    while (phase_s_ + kStMagEps >= period) {
        phase_s_ -= period;
        measure(field);
    }
}

// --- LIS2MDL ---

void Lis2mdlModel::reset() {
    regs_.fill(0);
    regs_[l2::kCfgA] = l2::kCfgAReset;
    regs_[l2::kIntCtrl] = l2::kIntCtrlReset;
    phase_s_ = 0;
}

double Lis2mdlModel::odr_hz() const { return l2::kOdrHz[(regs_[l2::kCfgA] >> 2) & 3]; }

std::uint8_t Lis2mdlModel::read(std::uint8_t reg) {
    reg &= 0x7f;
    if (reg == l2::kWhoAmI) return who_am_i;
    const std::uint8_t v = regs_[reg];
    if (reg == l2::kOutXL + 5) regs_[l2::kStatusReg] = 0;
    return v;
}

void Lis2mdlModel::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    if (reg == l2::kWhoAmI || reg == 0x64 || (reg >= l2::kStatusReg && reg <= l2::kTempOutL + 1))
        return;  // read-only
    if (reg == l2::kCfgA) {
        if (value & l2::kSoftRst) {
            reset();
            return;
        }
        value &= static_cast<std::uint8_t>(~l2::kReboot);
    }
    regs_[reg] = value;
}

void Lis2mdlModel::measure(const Vec3d& field) {
    for (std::size_t i = 0; i < 3; ++i) {
        // The hard-iron offset registers (same LSB) are subtracted from the output.
        const auto off = static_cast<std::int16_t>(regs_[l2::kOffsetXL + 2 * i] |
                                                   (regs_[l2::kOffsetXL + 2 * i + 1] << 8));
        const double counts = std::round(field[i] / kLsbUt) - off;
        put_le16(&regs_[l2::kOutXL + 2 * i],
                 static_cast<std::int16_t>(std::clamp(counts, -32768.0, 32767.0)));
    }
    if (regs_[l2::kStatusReg] & l2::kStatusZyxda) regs_[l2::kStatusReg] |= 0xf0;
    regs_[l2::kStatusReg] |= 0x0f;
    ++readings_produced;
}

void Lis2mdlModel::advance(double dt_s, const Vec3d& field) {
    const std::uint8_t md = regs_[l2::kCfgA] & l2::kMdMask;
    if (md == 0x01) {
        measure(field);
        regs_[l2::kCfgA] |= 0x03;  // single: back to idle
        return;
    }
    if (md != 0x00) {
        phase_s_ = 0;
        return;
    }
    const double period = 1.0 / odr_hz();
    phase_s_ += dt_s;
    while (phase_s_ + kStMagEps >= period) {
        phase_s_ -= period;
        measure(field);
    }
}

}  // namespace imud::models
