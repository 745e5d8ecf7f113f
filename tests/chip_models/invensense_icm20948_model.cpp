#include "tests/chip_models/invensense_icm20948_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "devices/units.hpp"

namespace imud::models {
namespace {
constexpr std::uint8_t kBankSel = 0x7f;
// bank 0
constexpr std::uint8_t kUserCtrl = 0x03, kLpConfig = 0x05, kPwrMgmt1 = 0x06, kIntPinCfg = 0x0f,
                       kMstStatus = 0x17, kIntStatus1 = 0x1a, kIntStatus2 = 0x1b, kAccel = 0x2d,
                       kExt00 = 0x3b, kFifoEn1 = 0x66, kFifoEn2 = 0x67, kFifoRst = 0x68,
                       kFifoMode = 0x69, kFifoCountH = 0x70, kFifoCountL = 0x71, kFifoRw = 0x72;
// bank 2
constexpr std::uint8_t kGyroDiv = 0x00, kGyroConfig1 = 0x01, kAccelConfig = 0x14;
// bank 3
constexpr std::uint8_t kSlv0Addr = 0x03, kSlv0Reg = 0x04, kSlv0Ctrl = 0x05, kSlv0Do = 0x06,
                       kSlv4Addr = 0x13, kSlv4Reg = 0x14, kSlv4Ctrl = 0x15, kSlv4Do = 0x16,
                       kSlv4Di = 0x17;
constexpr double kAccelLsb[] = {16384, 8192, 4096, 2048};
constexpr double kGyroLsb[] = {131, 65.5, 32.8, 16.4};
constexpr std::size_t kFifoSize = 512;
}  // namespace

class Icm20948Model::BypassPort final : public RegisterModel {
public:
    explicit BypassPort(Icm20948Model& icm) : icm_(icm) {}
    std::uint8_t read(std::uint8_t reg) override { return chip().read(reg); }
    void write(std::uint8_t reg, std::uint8_t value) override { chip().write(reg, value); }

private:
    Ak09916Model& chip() {
        if (!icm_.bypass_open()) throw bus::BusError("aux 12: NACK (the ICM's bypass is closed)");
        return icm_.ak;
    }
    Icm20948Model& icm_;
};

Icm20948Model::Icm20948Model() { hard_reset(); }
Icm20948Model::~Icm20948Model() = default;

void Icm20948Model::hard_reset() {
    for (auto& b : regs_) b.fill(0);
    regs_[0][0x00] = 0xea;
    regs_[0][kLpConfig] = 0x40;
    regs_[0][kPwrMgmt1] = 0x41;
    regs_[2][kGyroConfig1] = 0x01;
    regs_[2][kAccelConfig] = 0x01;
    bank_ = 0;
    fifo_.clear();
    t_ = 0;
}

bool Icm20948Model::bypass_open() const {
    return (regs_[0][kIntPinCfg] & 0x02) && !(regs_[0][kUserCtrl] & 0x20);
}

RegisterModel& Icm20948Model::bypass_port() {
    if (!port_) port_ = std::make_unique<BypassPort>(*this);
    return *port_;
}

double Icm20948Model::odr_hz() const {
    // GYRO_SMPLRT_DIV, GYRO_CONFIG_1: 1.125 kHz / (1 + GYRO_SMPLRT_DIV) with GYRO_FCHOICE = 1, else
    // 9 kHz.
    if (!(regs_[2][kGyroConfig1] & 0x01)) return 9000.0;
    return 1125.0 / (1.0 + regs_[2][kGyroDiv]);
}

std::uint8_t Icm20948Model::read(std::uint8_t reg) {
    if (reg == kBankSel) return static_cast<std::uint8_t>(bank_ << 4);
    auto& r = regs_[bank_];
    if (reg >= 0x80) return 0;
    if (bank_ == 1 && reg >= 0x02 && reg <= 0x04) return st_codes[3 + reg - 0x02];  // OTP
    if (bank_ == 1 && reg >= 0x0e && reg <= 0x10) return st_codes[reg - 0x0e];
    if (bank_ != 0) return r[reg];
    switch (reg) {
        case kPwrMgmt1:
            if (busy_ > 0) {
                --busy_;
                return static_cast<std::uint8_t>(r[reg] | 0x80);
            }
            return r[reg];
        case kIntStatus1:
        case kIntStatus2:
        case kMstStatus: {
            const std::uint8_t v = r[reg];
            r[reg] = 0;
            return v;
        }
        case kFifoCountH:
            latched_count_ = static_cast<std::uint16_t>(fifo_.size());
            return static_cast<std::uint8_t>((latched_count_ >> 8) & 0x1f);
        case kFifoCountL: {
            const std::uint16_t c = latched_count_;
            latched_count_ = static_cast<std::uint16_t>(fifo_.size());
            return static_cast<std::uint8_t>(c & 0xff);
        }
        case kFifoRw:
            if (!fifo_.empty()) {
                last_pop_ = fifo_.front();
                fifo_.pop_front();
            }
            return last_pop_;
        default: return r[reg];
    }
}

void Icm20948Model::write(std::uint8_t reg, std::uint8_t value) {
    if (reg >= 0x80) return;
    if (busy_ > 0 && !(bank_ == 0 && reg == kPwrMgmt1)) return;
    if (reg == kBankSel) {
        bank_ = static_cast<std::uint8_t>((value >> 4) & 3);
        ++bank_writes;
        return;
    }
    auto& r = regs_[bank_];
    if (bank_ == 0) {
        switch (reg) {
            case 0x00:  // WHO_AM_I
            case kMstStatus:
            case kIntStatus1:
            case kIntStatus2:
            case kFifoCountH:
            case kFifoCountL:
            case kFifoRw: return;
            case kPwrMgmt1:
                if (value & 0x80) {
                    hard_reset();
                    busy_ = reset_busy_reads;
                    return;
                }
                r[reg] = value;
                return;
            case kUserCtrl:
                r[reg] = static_cast<std::uint8_t>(value & ~0x0e);  // DMP/SRAM/I2C_MST resets clear
                return;
            case kFifoRst:
                r[reg] = static_cast<std::uint8_t>(value & 0x1f);
                if (value & 0x1f) fifo_.clear();  // held in reset while set
                return;
            default:
                if (reg >= kAccel && reg < kExt00 + 24) return;  // data: read-only
                r[reg] = value;
                return;
        }
    }
    if (bank_ == 3 && reg == kSlv4Di) return;
    r[reg] = value;
    if (bank_ == 3 && reg == kSlv4Ctrl && (value & 0x80) && (regs_[0][kUserCtrl] & 0x20))
        run_slv4();
}

std::uint8_t Icm20948Model::next_register(std::uint8_t reg) const {
    return (bank_ == 0 && reg == kFifoRw) ? reg : static_cast<std::uint8_t>(reg + 1);
}

void Icm20948Model::run_slv4() {
    auto& b3 = regs_[3];
    b3[kSlv4Ctrl] = static_cast<std::uint8_t>(b3[kSlv4Ctrl] & ~0x80);
    if ((b3[kSlv4Addr] & 0x7f) != Ak09916Model::kAddress) {
        regs_[0][kMstStatus] |= 0x10;  // I2C_SLV4_NACK
        return;
    }
    if (b3[kSlv4Addr] & 0x80)
        b3[kSlv4Di] = ak.read(b3[kSlv4Reg]);
    else
        ak.write(b3[kSlv4Reg], b3[kSlv4Do]);
    regs_[0][kMstStatus] |= 0x40;  // I2C_SLV4_DONE
}

void Icm20948Model::push_fifo(std::uint8_t b) {
    if (fifo_.size() >= kFifoSize) {
        regs_[0][kIntStatus2] |= 0x01;           // FIFO_OVERFLOW_INT for FIFO 0
        if (regs_[0][kFifoMode] & 0x01) return;  // snapshot: keep the old data
        fifo_.pop_front();
    }
    fifo_.push_back(b);
}

double Icm20948Model::st_force(std::size_t axis, bool gyro) const {
    const bool en =
        gyro ? (regs_[2][0x02] & (0x20u >> axis)) != 0 : (regs_[2][0x15] & (0x10u >> axis)) != 0;
    const std::size_t k = gyro ? 3 + axis : axis;
    if (!en || st_codes[k] == 0) return 0;
    return 2620.0 * std::pow(1.01, st_codes[k] - 1.0) / (gyro ? kGyroLsb[0] : kAccelLsb[0]) *
           st_gain[k];
}

void Icm20948Model::sample(const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    ++samples;
    auto& b0 = regs_[0];
    auto& b3 = regs_[3];
    const double alsb = kAccelLsb[(regs_[2][kAccelConfig] >> 1) & 3];
    const double glsb = kGyroLsb[(regs_[2][kGyroConfig1] >> 1) & 3];
    for (std::size_t i = 0; i < 3; ++i) {
        put_be16(&b0[kAccel + 2 * i],
                 quantize(acc[i] / kStandardGravity + st_force(i, false), alsb));
        put_be16(&b0[kAccel + 6 + 2 * i],
                 quantize(gyr[i] * 180.0 / std::numbers::pi + st_force(i, true), glsb));
    }
    // TEMP_OUT, with RoomTemp_Offset taken as 21 LSB: T = (TEMP_OUT - 21)/333.87 + 21.
    put_be16(&b0[kAccel + 12], quantize((temp_c - 21.0) + 21.0 / 333.87, 333.87));
    if ((b0[kUserCtrl] & 0x20) && (b3[kSlv0Ctrl] & 0x80)) {
        if ((b3[kSlv0Addr] & 0x7f) != Ak09916Model::kAddress) {
            b0[kMstStatus] |= 0x01;
        } else if (b3[kSlv0Addr] & 0x80) {
            std::uint8_t r = b3[kSlv0Reg];
            for (int i = 0; i < (b3[kSlv0Ctrl] & 0x0f); ++i) {
                b0[kExt00 + i] = ak.read(r);
                r = ak.next_register(r);
            }
        } else {
            ak.write(b3[kSlv0Reg], b3[kSlv0Do]);
        }
    }
    b0[kIntStatus1] |= 0x01;  // RAW_DATA_0_RDY_INT
    if (!(b0[kUserCtrl] & 0x40) || b0[kFifoRst]) return;
    const std::uint8_t en2 = b0[kFifoEn2];
    auto push = [&](std::uint8_t first, int n) {
        for (int i = 0; i < n; ++i) push_fifo(b0[first + i]);
    };
    if (en2 & 0x10) push(kAccel, 6);
    if (en2 & 0x02) push(kAccel + 6, 2);
    if (en2 & 0x04) push(kAccel + 8, 2);
    if (en2 & 0x08) push(kAccel + 10, 2);
    if (en2 & 0x01) push(kAccel + 12, 2);
    if ((b0[kFifoEn1] & 0x01) && (b3[kSlv0Ctrl] & 0x80)) push(kExt00, b3[kSlv0Ctrl] & 0x0f);
}

void Icm20948Model::advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2,
                            const Vec3d& mag_ut, double temp_c) {
    // Sample instant by sample instant, the AK09916 measuring in between (see InvMpuModel).
    double remaining = dt_s;
    while (remaining > 0) {
        const bool awake = busy_ == 0 && !(regs_[0][kPwrMgmt1] & 0x40);
        const double period = awake ? 1.0 / odr_hz() : 0.0;
        const double step = awake ? std::min(remaining, std::max(0.0, period - t_)) : remaining;
        ak.advance(step, ak_map.apply(mag_ut));
        remaining -= step;
        if (!awake) break;
        t_ += step;
        if (t_ >= period - 1e-12) {
            t_ = std::max(0.0, t_ - period);
            sample(gyr_rad_s, acc_m_s2, temp_c);
        }
    }
}

}  // namespace imud::models
