#include "tests/chip_models/invensense_mpu_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "devices/units.hpp"

namespace imud::models {
namespace {
constexpr std::uint8_t kSmplrtDiv = 0x19, kConfig = 0x1a, kGyroConfig = 0x1b, kAccelConfig = 0x1c;
constexpr std::uint8_t kAccelConfig2 = 0x1d, kFifoEn = 0x23, kI2cMstCtrl = 0x24;
constexpr std::uint8_t kSlv0Addr = 0x25, kSlv0Reg = 0x26, kSlv0Ctrl = 0x27;
constexpr std::uint8_t kSlv4Addr = 0x31, kSlv4Reg = 0x32, kSlv4Do = 0x33, kSlv4Ctrl = 0x34,
                       kSlv4Di = 0x35, kMstStatus = 0x36, kIntPinCfg = 0x37, kIntStatus = 0x3a;
constexpr std::uint8_t kAccelXoutH = 0x3b, kExtSens00 = 0x49, kSlv0Do = 0x63;
constexpr std::uint8_t kUserCtrl = 0x6a, kPwrMgmt1 = 0x6b, kFifoCountH = 0x72, kFifoCountL = 0x73,
                       kFifoRw = 0x74, kWhoAmI = 0x75;
// Sensitivities from the product specs (table 1): LSB/g, LSB/(°/s).
constexpr double kAccelLsb[] = {16384, 8192, 4096, 2048};
constexpr double kGyroLsb[] = {131, 65.5, 32.8, 16.4};
}  // namespace

class InvMpuModel::BypassPort final : public RegisterModel {
public:
    BypassPort(InvMpuModel& mpu, std::uint8_t address) : mpu_(mpu), address_(address) {}
    std::uint8_t read(std::uint8_t reg) override { return chip().read(reg); }
    void write(std::uint8_t reg, std::uint8_t value) override { chip().write(reg, value); }
    std::uint8_t next_register(std::uint8_t reg) const override {
        auto* c = mpu_.aux_at(address_);
        return c ? c->next_register(reg) : static_cast<std::uint8_t>(reg + 1);
    }

private:
    AuxChipModel& chip() {
        AuxChipModel* c = mpu_.aux_at(address_);
        if (!c || !mpu_.bypass_open())
            throw bus::BusError("aux " + std::to_string(address_) +
                                ": NACK (no device, or the MPU's bypass is closed)");
        return *c;
    }
    InvMpuModel& mpu_;
    std::uint8_t address_;
};

InvMpuModel::InvMpuModel(InvMpuModelChip chip) : chip_(chip) { hard_reset(); }
InvMpuModel::~InvMpuModel() = default;

void InvMpuModel::hard_reset() {
    regs_.fill(0);
    regs_[kPwrMgmt1] = chip_ == InvMpuModelChip::mpu6050 ? 0x40 : 0x01;
    regs_[kWhoAmI] = chip_ == InvMpuModelChip::mpu6050   ? 0x68
                     : chip_ == InvMpuModelChip::mpu6500 ? 0x70
                                                         : 0x71;
    fifo_.clear();
    t_ = 0;
}

std::size_t InvMpuModel::fifo_capacity() const {
    return chip_ == InvMpuModelChip::mpu6050 ? 1024 : 512;
}

bool InvMpuModel::sleeping() const { return busy_ > 0 || (regs_[kPwrMgmt1] & 0x40); }

bool InvMpuModel::bypass_open() const {
    return (regs_[kIntPinCfg] & 0x02) && !(regs_[kUserCtrl] & 0x20);
}

double InvMpuModel::odr_hz() const {
    // register 25: sample rate = gyro output rate / (1 + SMPLRT_DIV); the gyro output rate is 8 kHz
    // with DLPF_CFG 0 or 7, else 1 kHz (6500/9250: 32 kHz when FCHOICE_B is not 00).
    const std::uint8_t dlpf = regs_[kConfig] & 0x07;
    double rate = (dlpf == 0 || dlpf == 7) ? 8000.0 : 1000.0;
    if (chip_ != InvMpuModelChip::mpu6050 && (regs_[kGyroConfig] & 0x03)) return 32000.0;
    return rate / (1.0 + regs_[kSmplrtDiv]);
}

std::uint8_t InvMpuModel::read(std::uint8_t reg) {
    switch (reg) {
        case kPwrMgmt1:
            if (busy_ > 0) {
                --busy_;
                return static_cast<std::uint8_t>(regs_[kPwrMgmt1] | 0x80);
            }
            return regs_[kPwrMgmt1];
        case kIntStatus: {
            const std::uint8_t v = regs_[kIntStatus];
            regs_[kIntStatus] = 0;  // cleared by the read (INT_ANYRD_2CLEAR not modelled)
            return v;
        }
        case kMstStatus: {
            const std::uint8_t v = regs_[kMstStatus];
            regs_[kMstStatus] = 0;
            return v;
        }
        case kFifoCountH: {
            // FIFO_COUNTH latches the count for the following COUNTL read (RM-MPU-9250A registers
            // 114-115).
            latched_count_ = static_cast<std::uint16_t>(fifo_.size());
            const unsigned hi = latched_count_ >> 8;
            return static_cast<std::uint8_t>(chip_ == InvMpuModelChip::mpu6050 ? hi : hi & 0x1f);
        }
        case kFifoCountL: {
            const std::uint16_t c = latched_count_;
            latched_count_ = static_cast<std::uint16_t>(fifo_.size());
            return static_cast<std::uint8_t>(c & 0xff);
        }
        case kFifoRw:
            // Empty: the last byte read comes again (RM-MPU-6000A register 116 leaves the data
            // undefined).
            if (!fifo_.empty()) {
                last_pop_ = fifo_.front();
                fifo_.pop_front();
            }
            return last_pop_;
        default:
            if (chip_ != InvMpuModelChip::mpu6050) {  // the factory codes (OTP)
                if (reg <= 0x02) return st_codes[3 + reg];
                if (reg >= 0x0d && reg <= 0x0f) return st_codes[reg - 0x0d];
            }
            return regs_[reg];
    }
}

// The self-test force of GYRO_CONFIG / ACCEL_CONFIG [7:5], in g or dps: the factory response
// of the stored code (at full-scale code 0) times st_gain.
Vec3d InvMpuModel::st_force(std::uint8_t config, std::size_t first, double lsb_at_fs0) const {
    Vec3d f{};
    if (chip_ == InvMpuModelChip::mpu6050) return f;
    for (std::size_t i = 0; i < 3; ++i) {
        if (!(config & (0x80 >> i))) continue;
        const std::uint8_t code = st_codes[first + i];
        const double zero = first == 0 ? st_zero_accel_mg / 1000.0 : st_zero_gyro_dps;
        const double otp = code ? 2620.0 * std::pow(1.01, code - 1.0) / lsb_at_fs0 : zero;
        f[i] = otp * st_gain[first + i];
    }
    return f;
}

void InvMpuModel::write(std::uint8_t reg, std::uint8_t value) {
    if (busy_ > 0 && reg != kPwrMgmt1) return;  // still resetting
    switch (reg) {
        case kPwrMgmt1:
            if (value & 0x80) {
                hard_reset();
                busy_ = reset_busy_reads;
                return;
            }
            if (busy_ > 0) return;
            regs_[reg] = value;
            return;
        case kUserCtrl:
            if (value & 0x04) fifo_.clear();  // FIFO_RESET, clears itself
            regs_[reg] = static_cast<std::uint8_t>(value & ~0x07);
            return;
        case kSlv4Ctrl:
            regs_[reg] = value;
            if ((value & 0x80) && (regs_[kUserCtrl] & 0x20)) run_slv4();
            return;
        case kAccelConfig2:
            if (chip_ == InvMpuModelChip::mpu6050) return;  // no such register on the 6050
            regs_[reg] = value;
            return;
        case kWhoAmI:
        case kFifoCountH:
        case kFifoCountL:
        case kMstStatus:
        case kSlv4Di: return;  // read-only
        case kFifoRw:          // register 116: the host may write into the FIFO too
            push_fifo(value);
            return;
        default:
            if (reg >= kIntStatus && reg < kExtSens00 + 24) return;  // status and data: read-only
            regs_[reg] = value;
    }
}

std::uint8_t InvMpuModel::next_register(std::uint8_t reg) const {
    return reg == kFifoRw ? reg : static_cast<std::uint8_t>(reg + 1);
}

void InvMpuModel::attach_aux(std::uint8_t address, AuxChipModel& chip, AxisMap map) {
    aux_[address] = {&chip, map};
}

AuxChipModel* InvMpuModel::aux_at(std::uint8_t address) {
    auto it = aux_.find(address);
    return it == aux_.end() ? nullptr : it->second.chip;
}

RegisterModel& InvMpuModel::bypass_port(std::uint8_t address) {
    auto& p = ports_[address];
    if (!p) p = std::make_unique<BypassPort>(*this, address);
    return *p;
}

void InvMpuModel::run_slv4() {
    regs_[kSlv4Ctrl] = static_cast<std::uint8_t>(regs_[kSlv4Ctrl] & ~0x80);  // EN clears itself
    AuxChipModel* c = aux_at(regs_[kSlv4Addr] & 0x7f);
    if (!c) {
        regs_[kMstStatus] |= 0x10;  // I2C_SLV4_NACK
        return;
    }
    if (regs_[kSlv4Addr] & 0x80)
        regs_[kSlv4Di] = c->read(regs_[kSlv4Reg]);
    else
        c->write(regs_[kSlv4Reg], regs_[kSlv4Do]);
    regs_[kMstStatus] |= 0x40;  // I2C_SLV4_DONE
}

void InvMpuModel::run_slv0() {
    const std::uint8_t ctrl = regs_[kSlv0Ctrl];
    if (!(ctrl & 0x80)) return;
    AuxChipModel* c = aux_at(regs_[kSlv0Addr] & 0x7f);
    if (!c) {
        regs_[kMstStatus] |= 0x01;  // I2C_SLV0_NACK
        return;
    }
    if (regs_[kSlv0Addr] & 0x80) {
        std::uint8_t r = regs_[kSlv0Reg];
        for (int i = 0; i < (ctrl & 0x0f); ++i) {
            regs_[kExtSens00 + i] = c->read(r);
            r = c->next_register(r);
        }
    } else {
        c->write(regs_[kSlv0Reg], regs_[kSlv0Do]);
    }
}

void InvMpuModel::push_fifo(std::uint8_t b) {
    if (fifo_.size() >= fifo_capacity()) {
        regs_[kIntStatus] |= 0x10;  // FIFO_OFLOW_INT
        const bool keep_old = chip_ != InvMpuModelChip::mpu6050 && (regs_[kConfig] & 0x40);
        if (keep_old) return;
        fifo_.pop_front();
    }
    fifo_.push_back(b);
}

void InvMpuModel::sample(const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    ++samples;
    std::uint8_t* d = &regs_[kAccelXoutH];
    const double alsb = kAccelLsb[(regs_[kAccelConfig] >> 3) & 3];
    const double glsb = kGyroLsb[(regs_[kGyroConfig] >> 3) & 3];
    const Vec3d acc_st = st_force(regs_[kAccelConfig], 0, kAccelLsb[0]);
    const Vec3d gyr_st = st_force(regs_[kGyroConfig], 3, kGyroLsb[0]);
    for (std::size_t i = 0; i < 3; ++i) {
        put_be16(d + 2 * i, quantize(acc[i] / kStandardGravity + acc_st[i], alsb));
        put_be16(d + 8 + 2 * i, quantize(gyr[i] * 180.0 / std::numbers::pi + gyr_st[i], glsb));
    }
    const std::int16_t t = chip_ == InvMpuModelChip::mpu6050 ? quantize(temp_c - 36.53, 340.0)
                                                             : quantize(temp_c - 21.0, 333.87);
    put_be16(d + 6, t);
    if (regs_[kUserCtrl] & 0x20) run_slv0();
    regs_[kIntStatus] |= 0x01;  // DATA_RDY_INT
    if (!(regs_[kUserCtrl] & 0x40)) return;
    const std::uint8_t en = regs_[kFifoEn];
    auto push = [&](std::uint8_t first, int n) {
        for (int i = 0; i < n; ++i) push_fifo(regs_[first + i]);
    };
    if (en & 0x08) push(kAccelXoutH, 6);
    if (en & 0x80) push(0x41, 2);
    if (en & 0x40) push(0x43, 2);
    if (en & 0x20) push(0x45, 2);
    if (en & 0x10) push(0x47, 2);
    if ((en & 0x01) && (regs_[kSlv0Ctrl] & 0x80)) push(kExtSens00, regs_[kSlv0Ctrl] & 0x0f);
}

void InvMpuModel::advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2,
                          const Vec3d& mag_ut, double temp_c) {
    // Step from sample instant to sample instant, so the aux chips measure in between exactly
    // as they would in real time and the master's SLV0 read sees what was there at that instant.
    double remaining = dt_s;
    while (remaining > 0) {
        const bool awake = !sleeping();
        const double period = awake ? 1.0 / odr_hz() : 0.0;
        const double step = awake ? std::min(remaining, std::max(0.0, period - t_)) : remaining;
        for (auto& [addr, a] : aux_) a.chip->advance(step, a.map.apply(mag_ut));
        remaining -= step;
        if (!awake) break;
        t_ += step;
        if (t_ >= period - 1e-12) {
            t_ = std::max(0.0, t_ - period);
            sample(gyr_rad_s, acc_m_s2, temp_c);
        }
    }
}

Mpu9250Model::Mpu9250Model() {
    AxisMap m;
    m.src[0] = 1;
    m.src[1] = 0;
    m.src[2] = 2;
    m.sign[2] = -1;
    mpu.attach_aux(Ak8963Model::kAddress, ak, m);
}

}  // namespace imud::models
