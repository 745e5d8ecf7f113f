// LSM6DSO / LSM6DSOX / ISM330DHCX register model; see lsm6dsx_model.hpp.
#include "tests/chip_models/lsm6dsx_model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "devices/chips/st/lsm6dsx_regs.hpp"
#include "devices/units.hpp"

namespace imud::models {

namespace sx = chips::lsm6dsx;

namespace {

constexpr double kSxEps = 1e-9;

std::int16_t sx_quantise(double value, double lsb) {
    return static_cast<std::int16_t>(std::clamp(std::round(value / lsb), -32768.0, 32767.0));
}

void sx_put(std::uint8_t* p, std::int16_t v) {
    const auto u = static_cast<std::uint16_t>(v);
    p[0] = static_cast<std::uint8_t>(u & 0xff);
    p[1] = static_cast<std::uint8_t>(u >> 8);
}

constexpr double kTempBatchHz[4] = {0, 1.6, 12.5, 52};

}  // namespace

void Lsm6dsxModel::reset() {
    user_.fill(0);
    embedded_.fill(0);
    shub_.fill(0);
    user_[sx::kPinCtrl] = 0x3f;
    user_[sx::kCtrl3C] = sx::kCtrl3Reset;
    user_[sx::kCtrl9Xl] = sx::kCtrl9Reset;
    user_[sx::kWhoAmI] = who_am_i;  // so that peek() shows it too (a player copies it to i2c-stub)
    fifo_.clear();
    out_valid_ = false;
    ovr_ = ovr_latched_ = false;
    phase_s_ = g_phase_ = a_phase_ = t_phase_ = shub_phase_ = 0;
    tag_cnt_ = 0;
    wr_once_done_ = false;
}

std::array<std::uint8_t, 128>& Lsm6dsxModel::page() {
    const std::uint8_t f = user_[sx::kFuncCfgAccess];
    if (f & 0x80) return embedded_;
    if (f & 0x40) return shub_;
    return user_;
}

double Lsm6dsxModel::gyro_lsb() const {
    return sx::gyro_mdps_per_lsb(user_[sx::kCtrl2G]) * 1e-3 * std::numbers::pi / 180.0;
}
double Lsm6dsxModel::accel_lsb() const {
    return sx::accel_mg_per_lsb(user_[sx::kCtrl1Xl]) * 1e-3 * kStandardGravity;
}

double Lsm6dsxModel::rate() const {
    return std::max(sx::odr_code_hz(user_[sx::kCtrl1Xl] >> 4),
                    sx::odr_code_hz(user_[sx::kCtrl2G] >> 4));
}

std::uint8_t Lsm6dsxModel::next_register(std::uint8_t reg) const {
    if (!(user_[sx::kCtrl3C] & sx::kCtrl3IfInc)) return reg;
    if (reg == sx::kFifoDataOutZH && !(user_[sx::kFuncCfgAccess] & 0xc0))
        return sx::kFifoDataOutTag;  // the next word
    return static_cast<std::uint8_t>((reg + 1) & 0x7f);
}

std::uint8_t Lsm6dsxModel::read(std::uint8_t reg) {
    reg &= 0x7f;
    if (reg == sx::kFuncCfgAccess) return user_[reg];  // in every page
    auto& p = page();
    if (&p != &user_) return p[reg];
    if (reg == sx::kWhoAmI) return who_am_i;
    if (reg == sx::kOutTempL || reg == sx::kOutTempL + 1)
        user_[sx::kStatusReg] &= static_cast<std::uint8_t>(~sx::kStatusTda);
    if (reg >= sx::kOutXLG && reg < sx::kOutXLG + 6)
        user_[sx::kStatusReg] &= static_cast<std::uint8_t>(~sx::kStatusGda);
    if (reg >= sx::kOutXLA && reg < sx::kOutXLA + 6)
        user_[sx::kStatusReg] &= static_cast<std::uint8_t>(~sx::kStatusXlda);
    if (reg == sx::kFifoStatus1 || reg == sx::kFifoStatus2) {
        const auto n = static_cast<unsigned>(fifo_.size());
        if (reg == sx::kFifoStatus1) return static_cast<std::uint8_t>(n & 0xff);
        const unsigned wtm = user_[sx::kFifoCtrl1] | ((user_[sx::kFifoCtrl2] & 1u) << 8);
        const auto v = static_cast<std::uint8_t>(
            (wtm > 0 && n >= wtm ? sx::kStatus2WtmIa : 0) | (ovr_ ? sx::kStatus2OvrIa : 0) |
            (n >= sx::kFifoWords ? sx::kStatus2FullIa : 0) |
            (ovr_latched_ ? sx::kStatus2OvrLatched : 0) | ((n >> 8) & sx::kStatus2DiffMask));
        ovr_latched_ = false;  // cleared by reading FIFO_STATUS2
        return v;
    }
    if (reg >= sx::kFifoDataOutTag && reg <= sx::kFifoDataOutZH) {
        if (!out_valid_ && !fifo_.empty()) {
            out_ = fifo_.front();
            fifo_.pop_front();
            out_valid_ = true;
            ovr_ = false;  // a word is free again
        }
        const std::uint8_t v = out_valid_ ? out_[reg - sx::kFifoDataOutTag] : 0;
        if (reg == sx::kFifoDataOutZH) out_valid_ = false;  // the word has been read
        return v;
    }
    return user_[reg];
}

void Lsm6dsxModel::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    if (reg == sx::kFuncCfgAccess) {
        user_[reg] = value;
        return;
    }
    auto& p = page();
    if (&p == &shub_) {
        shub_write(reg, value);
        return;
    }
    if (&p != &user_) {
        p[reg] = value;
        return;
    }
    if (reg == sx::kWhoAmI || (reg >= 0x1a && reg <= 0x2d) || (reg >= 0x3a && reg <= 0x43) ||
        reg >= sx::kFifoDataOutTag)
        return;  // read-only
    if (reg == sx::kCtrl3C) {
        if (value & sx::kCtrl3SwReset) {
            reset();
            return;
        }
        value &= static_cast<std::uint8_t>(~sx::kCtrl3Boot);  // reboot done at once
    }
    if (reg == sx::kFifoCtrl4 && (value & sx::kFifoModeMask) == sx::kFifoModeBypass) {
        fifo_.clear();
        out_valid_ = false;
        ovr_ = ovr_latched_ = false;
    }
    if (reg == sx::kCtrl2G && who_am_i != sx::kWhoAmIIsm330dhcx)
        value &= 0xfe;  // bit 0 must be 0 on the LSM6DSO/DSOX
    user_[reg] = value;
}

void Lsm6dsxModel::push(std::uint8_t tag, const std::array<std::int16_t, 3>& v) {
    Word w{};
    w[0] = tag;
    for (std::size_t i = 0; i < 3; ++i) sx_put(&w[1 + 2 * i], v[i]);
    push_word(w);
}

void Lsm6dsxModel::push_word(Word w) {
    const std::uint8_t mode = user_[sx::kFifoCtrl4] & sx::kFifoModeMask;
    if (mode == sx::kFifoModeBypass) return;
    auto t = static_cast<std::uint8_t>((w[0] << sx::kTagShift) | (tag_cnt_ << 1));
    if (std::popcount(t) % 2) t |= 1;  // TAG_PARITY: the byte's parity comes out even
    w[0] = t;
    if (fifo_.size() >= sx::kFifoWords) {
        ++words_lost;
        if (mode == sx::kFifoModeFifo) return;  // FIFO mode: stops when full
        fifo_.pop_front();                      // continuous: the oldest word gives way
        ovr_ = ovr_latched_ = true;
    }
    fifo_.push_back(w);
}

void Lsm6dsxModel::sample(const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    const double odr_g = sx::odr_code_hz(user_[sx::kCtrl2G] >> 4);
    const double odr_a = sx::odr_code_hz(user_[sx::kCtrl1Xl] >> 4);
    // The self-test force, on every axis (CTRL5_C ST_XL[1:0], ST_G[3:2]).
    const std::uint8_t st = user_[sx::kCtrl5C];
    const double st_a = ((st & 3) == 1   ? 1
                         : (st & 3) == 2 ? -1
                                         : 0) *
                        st_accel_mg * 1e-3 * kStandardGravity;
    const double st_g = (((st >> 2) & 3) == 1   ? 1
                         : ((st >> 2) & 3) == 3 ? -1
                                                : 0) *
                        st_gyro_dps * std::numbers::pi / 180.0;
    std::array<std::int16_t, 3> g{}, a{};
    for (std::size_t i = 0; i < 3; ++i) {
        g[i] = sx_quantise(gyr[i] + st_g, gyro_lsb());
        a[i] = sx_quantise(acc[i] + st_a, accel_lsb());
    }
    const std::int16_t t = sx_quantise(temp_c - sx::kTempOffsetC, 1.0 / sx::kTempLsbPerC);
    sx_put(&user_[sx::kOutTempL], t);
    if (odr_g > 0) {
        for (std::size_t i = 0; i < 3; ++i) sx_put(&user_[sx::kOutXLG + 2 * i], g[i]);
        user_[sx::kStatusReg] |= sx::kStatusGda;
    }
    if (odr_a > 0) {
        for (std::size_t i = 0; i < 3; ++i) sx_put(&user_[sx::kOutXLA + 2 * i], a[i]);
        user_[sx::kStatusReg] |= sx::kStatusXlda;
    }
    user_[sx::kStatusReg] |= sx::kStatusTda;

    // Batching: each sensor at min(BDR, ODR), on the common sample clock.
    const double step = 1.0 / rate();
    const double bdr_g = std::min(sx::odr_code_hz(user_[sx::kFifoCtrl3] >> 4), odr_g);
    const double bdr_a = std::min(sx::odr_code_hz(user_[sx::kFifoCtrl3] & 0x0f), odr_a);
    const double bdr_t = kTempBatchHz[(user_[sx::kFifoCtrl4] >> 4) & 3];
    auto due = [&](double& ph, double hz) {
        if (hz <= 0) return false;
        ph += step;
        if (ph + kSxEps < 1.0 / hz) return false;
        ph -= 1.0 / hz;
        return true;
    };
    const bool bg = due(g_phase_, bdr_g), ba = due(a_phase_, bdr_a), bt = due(t_phase_, bdr_t);
    // The hub is triggered by the accelerometer's data-ready, at most at SHUB_ODR.
    std::vector<Word> hub;
    const double shub_hz = sx::kShubOdrHz[(shub_[sx::kSlv0Config] >> sx::kShubOdrShift) & 3];
    if ((shub_[sx::kMasterConfig] & sx::kMcMasterOn) && odr_a > 0 &&
        due(shub_phase_, std::min(shub_hz, odr_a)))
        hub = shub_cycle();
    if (!bg && !ba && !bt && hub.empty()) return;
    if (bg) push(sx::kTagGyro, g);
    if (ba) push(sx::kTagAccel, a);
    if (bt) push(sx::kTagTemp, {t, 0, 0});
    for (const auto& w : hub) push_word(w);
    tag_cnt_ = static_cast<std::uint8_t>((tag_cnt_ + 1) & 3);
    ++slots;
}

void Lsm6dsxModel::advance(double dt_s, const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    const double r = rate();
    if (r <= 0) {
        phase_s_ = 0;
        return;
    }
    const double period = 1.0 / r;
    phase_s_ += dt_s;
    while (phase_s_ + kSxEps >= period) {
        phase_s_ -= period;
        for (const auto& [addr, chip] : aux_) chip->advance(period, aux_field_ut);
        sample(gyr, acc, temp_c);
    }
}

}  // namespace imud::models
