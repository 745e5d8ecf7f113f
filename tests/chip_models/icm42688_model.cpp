// ICM-42688-P register model; see icm42688_model.hpp.
#include "tests/chip_models/icm42688_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "devices/chips/invensense/icm42688_regs.hpp"
#include "devices/units.hpp"

namespace imud::models {

namespace ic = chips::icm426xx;

namespace {

constexpr double kIcmEps = 1e-9;

std::int16_t icm_quantise(double value, double lsb) {
    return static_cast<std::int16_t>(std::clamp(std::round(value / lsb), -32767.0, 32767.0));
}

bool gyro_mode_on(std::uint8_t pwr) { return (pwr & 0x0c) == ic::kPwrGyroLn; }
bool accel_mode_on(std::uint8_t pwr) { return (pwr & 0x03) >= 0x02; }  // 10 LP, 11 LN

}  // namespace

double icm42688_gyro_lsb(std::uint8_t fs_code) {
    return std::numbers::pi / 180.0 / ic::gyro_lsb_per_dps(fs_code);
}
double icm42688_accel_lsb(std::uint8_t fs_code) {
    return kStandardGravity / ic::accel_lsb_per_g(fs_code);
}

void Icm42688Model::reset() {
    for (auto& b : banks_) b.fill(0);
    auto& b0 = banks_[0];
    b0[ic::kDriveConfig] = 0x05;
    b0[ic::kIntStatus] = ic::kIntStatusResetDone;
    b0[ic::kIntfConfig0] = ic::kIntf0Reset;
    b0[ic::kIntfConfig1] = 0x91;
    b0[ic::kGyroConfig0] = 0x06;   // ±2000 dps, 1 kHz
    b0[ic::kAccelConfig0] = 0x06;  // ±16 g, 1 kHz
    b0[ic::kGyroConfig1] = 0x16;
    b0[ic::kGyroAccelConfig0] = 0x11;
    b0[ic::kAccelConfig1] = 0x0d;
    b0[ic::kTmstConfig] = 0x23;
    b0[ic::kApexConfig0] = 0x82;
    b0[ic::kFsyncConfig] = 0x10;
    b0[ic::kIntConfig1] = ic::kIntConfig1AsyncReset;
    b0[ic::kIntSource0] = 0x10;
    b0[ic::kWhoAmI] = who_am_i;  // so that peek() shows it too (a player copies it to i2c-stub)
    for (std::uint8_t r = ic::kTempData1; r <= ic::kGyroDataZ0; r += 2) {
        b0[r] = 0x80;  // -32768: no data yet (big-endian at reset)
        b0[r + 1] = 0x00;
    }
    auto& b1 = banks_[1];
    b1[ic::kB1GyroConfigStatic2] = 0xa0;
    b1[ic::kB1GyroConfigStatic3] = 0x0d;
    b1[ic::kB1GyroConfigStatic4] = 0xaa;
    b1[ic::kB1GyroConfigStatic5] = 0x80;
    b1[ic::kB1IntfConfig4] = 0x83;
    b1[ic::kB1IntfConfig6] = 0x5f;
    auto& b2 = banks_[2];
    b2[ic::kB2AccelConfigStatic2] = 0x30;
    b2[ic::kB2AccelConfigStatic3] = 0x40;
    b2[ic::kB2AccelConfigStatic4] = 0x62;
    for (std::size_t i = 0; i < 3; ++i) {
        b1[ic::kB1XgStData + i] = gyro_st_code[i];
        b2[ic::kB2XaStData + i] = accel_st_code[i];
    }
    fifo_.clear();
    packet_sizes_.clear();
    count_latched_ = false;
    lost_ = 0;
    phase_s_ = 0;
    gyro_on_s_ = accel_on_s_ = -1;
    last_gyro_odr_ = 0x06;
    last_accel_odr_ = 0x06;
    odr_changed_g_ = odr_changed_a_ = false;
}

bool Icm42688Model::big_endian() const {
    return reg0(ic::kIntfConfig0) & ic::kIntf0SensorDataBigEndian;
}

void Icm42688Model::put16(std::uint8_t* p, std::int16_t v) const {
    const auto u = static_cast<std::uint16_t>(v);
    const auto hi = static_cast<std::uint8_t>(u >> 8), lo = static_cast<std::uint8_t>(u & 0xff);
    p[0] = big_endian() ? hi : lo;
    p[1] = big_endian() ? lo : hi;
}

double Icm42688Model::odr_hz() const {
    const std::uint8_t pwr = reg0(ic::kPwrMgmt0);
    if (gyro_mode_on(pwr)) return ic::odr_code_hz(reg0(ic::kGyroConfig0) & 0x0f);
    if (accel_mode_on(pwr)) return ic::odr_code_hz(reg0(ic::kAccelConfig0) & 0x0f);
    return 0;
}
double Icm42688Model::gyro_lsb() const { return icm42688_gyro_lsb(reg0(ic::kGyroConfig0) >> 5); }
double Icm42688Model::accel_lsb() const { return icm42688_accel_lsb(reg0(ic::kAccelConfig0) >> 5); }

std::uint8_t Icm42688Model::next_register(std::uint8_t reg) const {
    // FIFO_DATA is read in one burst without the address moving on.
    if ((reg0(ic::kRegBankSel) & 7) == 0 && reg == ic::kFifoData) return reg;
    return static_cast<std::uint8_t>((reg + 1) & 0x7f);
}

std::uint16_t Icm42688Model::fifo_count() const {
    if (!(reg0(ic::kIntfConfig0) & ic::kIntf0FifoCountRec))
        return static_cast<std::uint16_t>(fifo_.size());
    // In records: whole packets, a partly read one included.
    return static_cast<std::uint16_t>(packet_sizes_.size());
}

std::uint8_t Icm42688Model::read(std::uint8_t reg) {
    reg &= 0x7f;
    const std::uint8_t bank = reg0(ic::kRegBankSel) & 7;
    if (reg == ic::kRegBankSel) return bank;
    if (bank > 4) return 0;
    if (bank != 0) return banks_[bank][reg];
    const bool count_be = reg0(ic::kIntfConfig0) & ic::kIntf0FifoCountBigEndian;
    switch (reg) {
        case ic::kWhoAmI: return who_am_i;
        case ic::kIntStatus: {
            const std::uint8_t v = reg0(reg);
            reg0(reg) = 0;  // cleared on read
            return v;
        }
        case ic::kFifoCountH: {
            // Reading the first count register latches both (the pair is read in one burst).
            const std::uint16_t c = fifo_count();
            const auto hi = static_cast<std::uint8_t>(c >> 8), lo = static_cast<std::uint8_t>(c);
            count_latch_ = count_be ? lo : hi;
            count_latched_ = true;
            return count_be ? hi : lo;
        }
        case ic::kFifoCountL: {
            if (count_latched_) {
                count_latched_ = false;
                return count_latch_;
            }
            const std::uint16_t c = fifo_count();
            return count_be ? static_cast<std::uint8_t>(c) : static_cast<std::uint8_t>(c >> 8);
        }
        case ic::kFifoData: {
            if (fifo_.empty()) return 0xff;
            const std::uint8_t v = fifo_.front();
            fifo_.pop_front();
            if (--packet_sizes_.front() == 0) packet_sizes_.pop_front();
            return v;
        }
        case ic::kFifoLostPkt0: return static_cast<std::uint8_t>(lost_ & 0xff);
        case ic::kFifoLostPkt0 + 1: return static_cast<std::uint8_t>(lost_ >> 8);
        default: return reg0(reg);
    }
}

void Icm42688Model::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    if (reg == ic::kRegBankSel) {
        reg0(ic::kRegBankSel) = value & 7;
        return;
    }
    const std::uint8_t bank = reg0(ic::kRegBankSel) & 7;
    if (bank > 4) return;
    if (bank == 1 && reg >= ic::kB1XgStData && reg < ic::kB1XgStData + 3) return;  // factory
    if (bank == 2 && reg >= ic::kB2XaStData && reg < ic::kB2XaStData + 3) return;
    if (bank != 0) {
        banks_[bank][reg] = value;
        return;
    }
    if ((reg >= ic::kTempData1 && reg <= ic::kFifoData) || reg == ic::kWhoAmI ||
        reg == ic::kFifoLostPkt0 || reg == ic::kFifoLostPkt0 + 1 ||
        (reg >= ic::kIntStatus2 && reg <= ic::kIntStatus3))
        return;  // read-only
    switch (reg) {
        case ic::kDeviceConfig:
            if (value & ic::kSoftReset) {
                reset();
                return;
            }
            break;
        case ic::kSignalPathReset:
            if (value & ic::kFifoFlush) {
                fifo_.clear();
                packet_sizes_.clear();
            }
            return;  // the bits clear themselves
        case ic::kFifoConfig:
            if ((value & ic::kFifoModeMask) == ic::kFifoModeBypass) {
                fifo_.clear();
                packet_sizes_.clear();
            }
            break;
        case ic::kPwrMgmt0:
            if (gyro_mode_on(value) && !gyro_mode_on(reg0(reg))) gyro_on_s_ = 0;
            if (!gyro_mode_on(value)) gyro_on_s_ = -1;
            if (accel_mode_on(value) && !accel_mode_on(reg0(reg))) accel_on_s_ = 0;
            if (!accel_mode_on(value)) accel_on_s_ = -1;
            break;
        case ic::kGyroConfig0:
            if ((value & 0x0f) != last_gyro_odr_) odr_changed_g_ = true;
            last_gyro_odr_ = value & 0x0f;
            break;
        case ic::kAccelConfig0:
            if ((value & 0x0f) != last_accel_odr_) odr_changed_a_ = true;
            last_accel_odr_ = value & 0x0f;
            break;
        default: break;
    }
    reg0(reg) = value;
}

void Icm42688Model::push_packet(const std::vector<std::uint8_t>& pkt) {
    const bool stream = (reg0(ic::kFifoConfig) & ic::kFifoModeMask) == ic::kFifoModeStream;
    bool lost = false;
    if (fifo_.size() + pkt.size() > ic::kFifoBytes) {
        lost = true;
        if (!stream) {  // stop-on-full: the new packet is not written
            ++lost_;
            ++packets_lost;
        } else {
            // Stream: the oldest packets give way (a partly read one goes whole).
            while (fifo_.size() + pkt.size() > ic::kFifoBytes) {
                fifo_.erase(fifo_.begin(),
                            fifo_.begin() + static_cast<long>(packet_sizes_.front()));
                packet_sizes_.pop_front();
                ++lost_;
                ++packets_lost;
            }
        }
    }
    if (!lost || stream) {
        fifo_.insert(fifo_.end(), pkt.begin(), pkt.end());
        packet_sizes_.push_back(pkt.size());
    }
    if (lost || fifo_.size() == ic::kFifoBytes) reg0(ic::kIntStatus) |= ic::kIntStatusFifoFull;
    const unsigned wm = reg0(ic::kFifoConfig2) | ((reg0(ic::kFifoConfig3) & 0x0f) << 8);
    if (wm > 0 && fifo_count() >= wm) reg0(ic::kIntStatus) |= ic::kIntStatusFifoThs;
}

double Icm42688Model::self_test_shift(std::size_t axis, bool gyro) const {
    // The electrostatic self-test force moves an enabled axis by its factory response (in LSB at
    // the configured full scale, as TDK's formula gives it); the accelerometer's needs
    // ACCEL_ST_POWER too.
    const std::uint8_t st = reg0(ic::kSelfTestConfig);
    const auto bit = static_cast<unsigned>(gyro ? axis : 3 + axis);
    if (!(st & (1u << bit))) return 0;
    if (!gyro && !(st & ic::kSelfTestAccelPower)) return 0;
    const unsigned fs = (reg0(gyro ? ic::kGyroConfig0 : ic::kAccelConfig0) >> 5) & 7;
    const std::uint8_t code = gyro ? gyro_st_code[axis] : accel_st_code[axis];
    return ic::self_test_otp_lsb(fs, code) * self_test_scale * (gyro ? gyro_lsb() : accel_lsb());
}

void Icm42688Model::sample(const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    const std::uint8_t pwr = reg0(ic::kPwrMgmt0);
    const bool g_ok = gyro_on_s_ >= gyro_startup_s - kIcmEps && gyro_mode_on(pwr);
    const bool a_ok = accel_on_s_ >= accel_startup_s - kIcmEps && accel_mode_on(pwr);
    std::array<std::int16_t, 3> g{}, a{};
    for (std::size_t i = 0; i < 3; ++i) {
        g[i] =
            g_ok ? icm_quantise(gyr[i] + self_test_shift(i, true), gyro_lsb()) : ic::kDataInvalid;
        a[i] =
            a_ok ? icm_quantise(acc[i] + self_test_shift(i, false), accel_lsb()) : ic::kDataInvalid;
    }
    const bool temp_on = !(pwr & ic::kPwrTempDis);
    const auto t16 = temp_on ? icm_quantise(temp_c - ic::kTempOffsetC, 1.0 / ic::kTempRegLsbPerC)
                             : ic::kDataInvalid;
    const auto t8 = static_cast<std::int8_t>(
        temp_on ? std::clamp(std::round((temp_c - ic::kTempOffsetC) * ic::kTempFifoLsbPerC), -127.0,
                             127.0)
                : -128.0);
    put16(&reg0(ic::kTempData1), t16);
    for (std::size_t i = 0; i < 3; ++i) {
        put16(&reg0(static_cast<std::uint8_t>(ic::kAccelDataX1 + 2 * i)), a[i]);
        put16(&reg0(static_cast<std::uint8_t>(ic::kGyroDataX1 + 2 * i)), g[i]);
    }
    reg0(ic::kIntStatus) |= ic::kIntStatusDataRdy;
    ++samples_produced;

    if ((reg0(ic::kFifoConfig) & ic::kFifoModeMask) == ic::kFifoModeBypass) return;
    const std::uint8_t cfg1 = reg0(ic::kFifoConfig1);
    const bool fa = cfg1 & ic::kFifo1AccelEn, fg = cfg1 & ic::kFifo1GyroEn;
    if (!fa && !fg) return;
    std::vector<std::uint8_t> pkt;
    std::uint8_t h =
        static_cast<std::uint8_t>((fa ? ic::kHeaderAccel : 0) | (fg ? ic::kHeaderGyro : 0));
    if (fa && odr_changed_a_) h |= ic::kHeaderOdrAccel;
    if (fg && odr_changed_g_) h |= ic::kHeaderOdrGyro;
    odr_changed_a_ = odr_changed_g_ = false;
    const std::uint8_t tmst = reg0(ic::kTmstConfig);
    const bool both = fa && fg;
    if (both && (tmst & ic::kTmstEn)) h |= ic::kHeaderTmstOdr;
    pkt.push_back(h);
    auto add16 = [&](std::int16_t v) {
        std::uint8_t b[2];
        put16(b, v);
        pkt.push_back(b[0]);
        pkt.push_back(b[1]);
    };
    if (fa)
        for (auto v : a) add16(v);
    if (fg)
        for (auto v : g) add16(v);
    pkt.push_back(static_cast<std::uint8_t>(t8));
    if (both) {
        // The ODR timestamp: the chip's µs counter (16 µs with TMST_RES), or the time since the
        // previous sample with TMST_DELTA_EN; 16 bits of it.
        const double res = (tmst & ic::kTmstRes16us) ? 16.0 : 1.0;
        const double t = (tmst & ic::kTmstDeltaEn) ? time_us_ - last_odr_us_ : time_us_;
        const auto ticks = static_cast<std::uint64_t>(std::llround(t / res));
        add16(static_cast<std::int16_t>(
            static_cast<std::uint16_t>((tmst & ic::kTmstEn) ? ticks & 0xffff : 0)));
    }
    last_odr_us_ = time_us_;
    push_packet(pkt);
}

void Icm42688Model::advance(double dt_s, const Vec3d& gyr, const Vec3d& acc, double temp_c) {
    const double odr = odr_hz();
    const double start_us = time_us_;
    if (odr <= 0) {
        phase_s_ = 0;
        time_us_ += dt_s * 1e6;
        return;
    }
    const double period = 1.0 / odr;
    double t = phase_s_ + dt_s;
    double elapsed = -phase_s_;  // from the last sample to the start of this step
    while (t + kIcmEps >= period) {
        t -= period;
        elapsed += period;
        time_us_ = start_us + elapsed * 1e6;
        if (gyro_on_s_ >= 0) gyro_on_s_ += period;
        if (accel_on_s_ >= 0) accel_on_s_ += period;
        sample(gyr, acc, temp_c);
    }
    phase_s_ = t;
    time_us_ = start_us + dt_s * 1e6;
}

std::uint8_t Icm42688Bank0View::read(std::uint8_t reg) {
    m_.write(ic::kRegBankSel, 0);
    return m_.read(reg);
}

void Icm42688Bank0View::write(std::uint8_t reg, std::uint8_t value) {
    if ((reg & 0x7f) == ic::kRegBankSel) return;
    m_.write(ic::kRegBankSel, 0);
    m_.write(reg, value);
}

}  // namespace imud::models
