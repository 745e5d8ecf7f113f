// LSM9DS1 register model; see lsm9ds1_model.hpp for what is modelled and why.
#include "tests/chip_models/lsm9ds1_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "devices/chips/st/lsm9ds1_regs.hpp"
#include "devices/units.hpp"

namespace imud::models {

namespace r = chips::lsm9ds1;

namespace {

constexpr double kEps = 1e-9;  // s: a period that ends exactly at dt still counts

std::int16_t quantise(double value, double lsb) {
    const double n = std::round(value / lsb);
    return static_cast<std::int16_t>(std::clamp(n, -32768.0, 32767.0));
}

void put_le16(std::uint8_t* p, std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    p[0] = static_cast<std::uint8_t>(u & 0xff);
    p[1] = static_cast<std::uint8_t>(u >> 8);
}

/// Rate of a menu code, 0 = off. Accelerometer-only ODR_XL codes (CTRL_REG6_XL).
constexpr std::array<double, 7> kOdrXlHz = {0, 10, 50, 119, 238, 476, 952};

}  // namespace

double lsm9ds1_accel_lsb(std::uint8_t ctrl6) {
    // FS_XL: 00 ±2 g, 01 ±16 g, 10 ±4 g, 11 ±8 g; Table 3 sensitivities in mg/LSB.
    static constexpr double mg[4] = {0.061, 0.732, 0.122, 0.244};
    return mg[(ctrl6 >> 3) & 3] * 1e-3 * kStandardGravity;
}

double lsm9ds1_gyro_lsb(std::uint8_t ctrl1) {
    // FS_G: 00 245, 01 500, 10 not available (treated as 245), 11 2000 dps; Table 3.
    static constexpr double mdps[4] = {8.75, 17.50, 8.75, 70.0};
    return mdps[(ctrl1 >> 3) & 3] * 1e-3 * std::numbers::pi / 180.0;
}

double lsm9ds1_mag_lsb(std::uint8_t ctrl2m) {
    // FS: ±4/8/12/16 gauss; Table 3 in mgauss/LSB; 1 mgauss = 0.1 µT.
    static constexpr double mgauss[4] = {0.14, 0.29, 0.43, 0.58};
    return mgauss[(ctrl2m >> 5) & 3] * 0.1;
}

// --- accelerometer / gyroscope ---

void Lsm9ds1AgModel::reset() {
    regs_.fill(0);
    regs_[r::kCtrlReg4] = 0x38;    // gyro X, Y, Z outputs enabled
    regs_[r::kCtrlReg5Xl] = 0x38;  // accel X, Y, Z outputs enabled
    regs_[r::kCtrlReg8] = r::kCtrl8Reset;
    fifo_.clear();
    current_.fill(0);
    ovrn_ = false;
    phase_s_ = 0;
}

bool Lsm9ds1AgModel::fifo_on() const {
    return (regs_[r::kCtrlReg9] & r::kCtrl9FifoEn) &&
           (regs_[r::kFifoCtrl] & r::kFifoModeMask) != r::kFifoModeBypass;
}

double Lsm9ds1AgModel::odr_hz() const {
    const unsigned g = regs_[r::kCtrlReg1G] >> 5;
    if (g >= 1 && g <= 6) return r::kOdrHz[g - 1];
    const unsigned xl = regs_[r::kCtrlReg6Xl] >> 5;
    return xl <= 6 ? kOdrXlHz[xl] : 0;
}

std::uint8_t Lsm9ds1AgModel::next_register(std::uint8_t reg) const {
    // Multiple-byte access increments the address only with IF_ADD_INC (CTRL_REG8).
    if (!(regs_[r::kCtrlReg8] & r::kCtrl8IfAddInc)) return reg;
    return static_cast<std::uint8_t>((reg + 1) & 0x7f);
}

std::uint8_t Lsm9ds1AgModel::read(std::uint8_t reg) {
    reg &= 0x7f;
    if (reg == r::kWhoAmI) return who_am_i;
    if (reg == r::kStatusReg || reg == r::kStatusReg2) return regs_[r::kStatusReg];
    if (reg == r::kOutTempL || reg == r::kOutTempL + 1) {
        regs_[r::kStatusReg] &= static_cast<std::uint8_t>(~r::kStatusTda);
        return regs_[reg];
    }
    if (reg >= r::kOutXLG && reg < r::kOutXLG + 6) {
        regs_[r::kStatusReg] &= static_cast<std::uint8_t>(~r::kStatusGda);
        return shown()[reg - r::kOutXLG];
    }
    if (reg >= r::kOutXLXl && reg <= r::kOutZHXl) {
        regs_[r::kStatusReg] &= static_cast<std::uint8_t>(~r::kStatusXlda);
        const std::uint8_t v = shown()[6 + (reg - r::kOutXLXl)];
        if (reg == r::kOutZHXl && fifo_on() && !fifo_.empty()) {
            current_ = fifo_.front();
            fifo_.pop_front();
            ovrn_ = false;  // a level is free again
        }
        return v;
    }
    if (reg == r::kFifoSrc) {
        const auto fss = static_cast<unsigned>(std::min(fifo_.size(), r::kFifoDepth));
        const unsigned fth = regs_[r::kFifoCtrl] & 0x1f;
        return static_cast<std::uint8_t>((fss >= fth ? r::kFifoSrcFth : 0) |
                                         (ovrn_ ? r::kFifoSrcOvrn : 0) | fss);
    }
    return regs_[reg];
}

void Lsm9ds1AgModel::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    switch (reg) {
        case r::kWhoAmI:
        case r::kStatusReg:
        case r::kStatusReg2:
        case r::kFifoSrc: return;  // read-only
        case r::kCtrlReg8:
            if (value & r::kCtrl8SwReset) {
                reset();  // every register back to its default; SW_RESET reads back 0
                return;
            }
            regs_[reg] = static_cast<std::uint8_t>(value & ~r::kCtrl8Boot);  // BOOT self-clears
            return;
        case r::kFifoCtrl:
            // Bypass empties the FIFO (3.5.1, 3.5.2).
            if ((value & r::kFifoModeMask) == r::kFifoModeBypass) {
                fifo_.clear();
                ovrn_ = false;
            }
            regs_[reg] = value;
            return;
        default:
            if ((reg >= 0x15 && reg <= 0x1d) || (reg >= 0x26 && reg <= 0x2d)) return;  // outputs
            regs_[reg] = value;
    }
}

void Lsm9ds1AgModel::advance(double dt_s, const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    const double odr = odr_hz();
    if (odr <= 0) {
        phase_s_ = 0;
        return;
    }
    const bool gyro_on = (regs_[r::kCtrlReg1G] >> 5) != 0;
    const double period = 1.0 / odr;
    phase_s_ += dt_s;
    while (phase_s_ + kEps >= period) {
        phase_s_ -= period;
        Level lv{};
        const double gl = lsm9ds1_gyro_lsb(regs_[r::kCtrlReg1G]);
        const double al = lsm9ds1_accel_lsb(regs_[r::kCtrlReg6Xl]);
        const bool st_g = regs_[r::kCtrlReg10] & r::kCtrl10StG;
        const bool st_xl = regs_[r::kCtrlReg10] & r::kCtrl10StXl;
        for (std::size_t i = 0; i < 3; ++i) {
            const double g = gyr[i] + (st_g ? st_gyro_dps[i] * std::numbers::pi / 180.0 : 0);
            const double a = acc[i] + (st_xl ? st_accel_mg[i] * 1e-3 * kStandardGravity : 0);
            if (gyro_on) put_le16(&lv[2 * i], quantise(g, gl));
            put_le16(&lv[6 + 2 * i], quantise(a, al));
        }
        put_le16(&regs_[r::kOutTempL], quantise(temp_c - r::kTempOffsetC, 1.0 / r::kTempLsbPerC));
        regs_[r::kStatusReg] |= static_cast<std::uint8_t>(r::kStatusTda | r::kStatusXlda |
                                                          (gyro_on ? r::kStatusGda : 0));
        ++sets_produced;
        const std::uint8_t mode = regs_[r::kFifoCtrl] & r::kFifoModeMask;
        if (!fifo_on()) {
            current_ = lv;
        } else if (mode == r::kFifoModeContinuous) {
            // Continuous mode: the oldest level is overwritten and OVRN raised (3.5.3).
            fifo_.push_back(lv);
            if (fifo_.size() > r::kFifoDepth) {
                fifo_.pop_front();
                ovrn_ = true;
            }
        } else if (fifo_.size() < r::kFifoDepth) {
            fifo_.push_back(lv);  // FIFO mode: stops collecting when full (3.5.2)
        }
    }
}

// --- magnetometer ---

void Lsm9ds1MagModel::reset() {
    regs_.fill(0);
    regs_[r::kCtrlReg1M] = r::kCtrl1MReset;
    regs_[r::kCtrlReg3M] = r::kCtrl3MReset;
    regs_[r::kIntCfgM] = 0x08;
    phase_s_ = 0;
}

double Lsm9ds1MagModel::odr_hz() const { return r::kMagOdrHz[(regs_[r::kCtrlReg1M] >> 2) & 7]; }

std::uint8_t Lsm9ds1MagModel::read(std::uint8_t reg) {
    reg &= 0x7f;
    if (reg == r::kWhoAmIM) return who_am_i;
    const std::uint8_t v = regs_[reg];
    if (reg == r::kOutXLM + 5) regs_[r::kStatusRegM] = 0;  // the set has been read
    return v;
}

void Lsm9ds1MagModel::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    if (reg == r::kWhoAmIM || (reg >= r::kStatusRegM && reg <= r::kOutXLM + 5)) return;
    if (reg == r::kCtrlReg2M && (value & r::kCtrl2MSoftRst)) {
        reset();  // configuration and user registers to their defaults; the bit reads back 0
        return;
    }
    if (reg == r::kCtrlReg2M) value &= static_cast<std::uint8_t>(~r::kCtrl2MReboot);
    regs_[reg] = value;
}

void Lsm9ds1MagModel::measure(const Vec3d& field) {
    const double lsb = lsm9ds1_mag_lsb(regs_[r::kCtrlReg2M]);
    for (std::size_t i = 0; i < 3; ++i)
        put_le16(&regs_[r::kOutXLM + 2 * i], quantise(field[i], lsb));
    // A set not read before the next one arrives is an overrun (STATUS_REG_M ZYXOR, XOR..ZOR).
    if (regs_[r::kStatusRegM] & r::kStatusMZyxda) regs_[r::kStatusRegM] |= 0xf0;
    regs_[r::kStatusRegM] |= 0x0f;
    ++readings_produced;
}

void Lsm9ds1MagModel::advance(double dt_s, const Vec3d& field) {
    const std::uint8_t md = regs_[r::kCtrlReg3M] & r::kCtrl3MMdMask;
    if (md == 0x01) {  // single conversion, then power-down (MD = 11)
        measure(field);
        regs_[r::kCtrlReg3M] |= r::kCtrl3MMdMask;
        return;
    }
    if (md != r::kCtrl3MContinuous) {
        phase_s_ = 0;
        return;
    }
    const double period = 1.0 / odr_hz();
    phase_s_ += dt_s;
    while (phase_s_ + kEps >= period) {
        phase_s_ -= period;
        measure(field);
    }
}

}  // namespace imud::models
