// BNO055 register model; see bno055_model.hpp.
#include "tests/chip_models/bno055_model.hpp"

#include <algorithm>
#include <cmath>

#include "devices/chips/bosch/bno055_regs.hpp"

namespace imud::models {

namespace b = chips::bno055;

namespace {
void put_i16(std::uint8_t* p, double v) {
    const auto n = static_cast<std::int16_t>(std::clamp(std::round(v), -32768.0, 32767.0));
    const auto u = static_cast<std::uint16_t>(n);
    p[0] = static_cast<std::uint8_t>(u & 0xff);
    p[1] = static_cast<std::uint8_t>(u >> 8);
}
}  // namespace

void Bno055Model::reset() {
    regs_.fill(0);
    regs_[b::kChipId] = chip_id;
    regs_[0x01] = b::kAccIdValue;
    regs_[0x02] = b::kMagIdValue;
    regs_[0x03] = b::kGyrIdValue;
    regs_[b::kStResult] = st_result;  // what a copy of the register file (peek) shows
    regs_[0x3b] = 0x80;  // UNIT_SEL reset value: Android orientation, m/s², dps, degrees, °C
    regs_[b::kOprMode] = b::kModeConfig;
    regs_[0x41] = 0x24;  // AXIS_MAP_CONFIG
    page_ = 0;
    switch_ms_ = 0;
}

bool Bno055Model::busy() const {
    if (!enforce_timing || switch_ms_ == 0) return false;
    return std::chrono::steady_clock::now() - switched_ < std::chrono::milliseconds(switch_ms_);
}

std::uint8_t Bno055Model::read(std::uint8_t reg) {
    reg &= 0x7f;
    if (page_ != 0) return reg == b::kPageId ? page_ : 0;
    if (reg == b::kChipId) return chip_id;
    if (reg == b::kCalibStat) return calib_stat;
    if (reg == b::kStResult) return st_result;
    if (reg == b::kSysStatus) {
        const std::uint8_t m = regs_[b::kOprMode];
        return m == b::kModeConfig ? 0 : (m >= 0x08 ? 5 : 6);
    }
    return regs_[reg];
}

void Bno055Model::write(std::uint8_t reg, std::uint8_t value) {
    reg &= 0x7f;
    if (busy()) {
        ++early_writes;
        return;
    }
    if (reg == b::kPageId) {
        page_ = value & 1;
        return;
    }
    if (page_ != 0) return;
    const bool config = regs_[b::kOprMode] == b::kModeConfig;
    if (reg == b::kOprMode) {
        const std::uint8_t m = value & 0x0f;
        if (m == regs_[b::kOprMode]) return;
        switch_ms_ = !enforce_timing ? 0 : m == b::kModeConfig ? 19 : 7;
        switched_ = std::chrono::steady_clock::now();
        regs_[b::kOprMode] = m;
        modes.push_back(m);
        return;
    }
    if (reg == b::kSysTrigger) {
        regs_[reg] = value & 0x80;  // CLK_SEL stays; the trigger bits read back 0
        return;
    }
    const bool calib = reg >= b::kCalibData && reg < b::kCalibData + b::kCalibLen;
    const bool config_only =
        calib || reg == b::kUnitSel || reg == b::kPwrMode || reg == 0x41 || reg == 0x42;
    if (reg < b::kPageId || (reg >= b::kAccData && reg <= b::kSysErr) || reg > 0x6a) return;
    if (config_only && !config) {
        ++refused_writes;
        return;
    }
    if (calib) calib_writes.emplace_back(reg, value);
    regs_[reg] = value;
}

void Bno055Model::set_readings(const Vec3d& acc, const Vec3d& gyr, const Vec3d& mag, double temp_c,
                               const std::array<double, 4>& quat) {
    const std::uint8_t m = regs_[b::kOprMode];
    if (m == b::kModeConfig) return;  // the data registers hold their last values
    const bool rps = regs_[b::kUnitSel] & 0x02;
    const bool mg = regs_[b::kUnitSel] & 0x01;
    for (std::size_t i = 0; i < 3; ++i) {
        put_i16(&regs_[b::kAccData + 2 * i], mg ? acc[i] / 9.80665 * 1000.0 : acc[i] * 100.0);
        put_i16(&regs_[b::kMagData + 2 * i], mag[i] * 16.0);
        put_i16(&regs_[b::kGyrData + 2 * i], rps ? gyr[i] * 900.0 : gyr[i] * 180.0 / M_PI * 16.0);
    }
    const bool fusion = m >= 0x08;
    for (std::size_t i = 0; i < 4; ++i)
        put_i16(&regs_[b::kQuaData + 2 * i], fusion ? quat[i] * 16384.0 : 0.0);
    regs_[b::kTemp] = static_cast<std::uint8_t>(static_cast<std::int8_t>(std::lround(temp_c)));
}

}  // namespace imud::models
