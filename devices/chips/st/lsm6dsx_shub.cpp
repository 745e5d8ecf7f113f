// LSM6DSO-family sensor hub: one-shot slave transfers and the continuous magnetometer read; see
// lsm6dsx_shub.hpp.
#include "devices/chips/st/lsm6dsx_shub.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

#include "devices/byte_order.hpp"
#include "devices/chips/mag/lis2mdl.hpp"
#include "devices/chips/mag/lis3mdl.hpp"
#include "devices/chips/st/lsm6dsx_regs.hpp"
#include "devices/format_number.hpp"

namespace imud::chips::lsm6dsx {

namespace {

// After the master is switched on the first full cycle ends within two trigger periods (the
// kernel waits as long); then STATUS_MASTER is polled once a period, this many times.
constexpr int kShubDonePolls = 10;

// The LIS3MDL at ±4 gauss (what lis3mdl.cpp sets), the LIS2MDL's fixed 1.5 mgauss.
constexpr ShubMagSpec kShubMags[] = {
    {"lis2mdl", lis2mdl::kOutXL, lis2mdl::kMgaussPerLsb * 0.1},
    {"lis3mdl", lis3mdl::kOutXL, 100.0 / lis3mdl::kLsbPerGauss[0]},
    {"lis3mdl_1c", lis3mdl::kOutXL, 100.0 / lis3mdl::kLsbPerGauss[0]},
};

std::uint8_t shub_odr_code(double mag_hz) {
    // The slowest SHUB_ODR that still reads every measurement.
    for (std::size_t i = kShubOdrHz.size(); i-- > 0;)
        if (kShubOdrHz[i] + 1e-9 >= mag_hz) return static_cast<std::uint8_t>(i);
    return 0;
}

}  // namespace

// --- ShubBus ---

ShubBus::ShubBus(bus::RegisterBus& host, std::uint8_t address, bus::BusQuirks quirks,
                 double accel_hz, bool pullup, ShubSleep sleep)
    : host_(host),
      address_(static_cast<std::uint8_t>(address & 0x7f)),
      quirks_(quirks),
      period_(static_cast<std::int64_t>(std::ceil(1e6 / std::max(accel_hz, 1.0)))),
      pullup_(pullup ? kMcShubPuEn : 0),
      sleep_(std::move(sleep)) {
    if (!sleep_) sleep_ = [](std::chrono::microseconds d) { std::this_thread::sleep_for(d); };
}

std::string ShubBus::name() const {
    return host_.name() + " sensor hub " + format_hex_byte(address_);
}

void ShubBus::select(std::uint8_t page) { host_.write_u8(kFuncCfgAccess, page); }

void ShubBus::read(std::uint8_t reg, std::span<std::uint8_t> out) {
    while (!out.empty()) {
        const std::size_t n = std::min(out.size(), max_burst());
        const auto sub = static_cast<std::uint8_t>(reg | (n > 1 ? quirks_.burst_flag : 0));
        select(kPageShub);
        const std::array<std::uint8_t, 3> slv0 = {static_cast<std::uint8_t>(address_ << 1 | 1), sub,
                                                  static_cast<std::uint8_t>(n)};
        host_.write(kSlv0Add, slv0);
        run(kMcMasterOn, kSmEndop, reg);
        select(kPageShub);
        host_.read(kSensorHub1, out.first(n));
        select(kPageUser);
        out = out.subspan(n);
        reg = static_cast<std::uint8_t>(reg + n);
    }
}

void ShubBus::write(std::uint8_t reg, std::span<const std::uint8_t> data) {
    for (const std::uint8_t b : data) {
        select(kPageShub);
        const std::array<std::uint8_t, 3> slv0 = {static_cast<std::uint8_t>(address_ << 1), reg, 0};
        host_.write(kSlv0Add, slv0);
        host_.write_u8(kDatawriteSlv0, b);
        run(kMcMasterOn | kMcWriteOnce, kSmWrOnceDone, reg);
        select(kPageUser);
        reg = static_cast<std::uint8_t>(reg + 1);
    }
}

void ShubBus::run(std::uint8_t master_config, std::uint8_t done, std::uint8_t reg) {
    host_.write_u8(kMasterConfig, static_cast<std::uint8_t>(master_config | pullup_));
    select(kPageUser);
    sleep_(2 * period_);
    std::uint8_t st = 0;
    for (int i = 0;; ++i) {
        st = host_.read_u8(kStatusMasterMainpage);
        if ((st & (kSmSlave0Nack | done)) || i == kShubDonePolls) break;
        sleep_(period_);
    }
    // Master off and SLV0 cleared: no further cycle repeats this transfer.
    select(kPageShub);
    host_.write_u8(kMasterConfig, pullup_);
    const std::array<std::uint8_t, 3> zero{};
    host_.write(kSlv0Add, zero);
    if (st & kSmSlave0Nack) {
        select(kPageUser);
        throw ShubError(name() + ": NACK at register " + format_hex_byte(reg));
    }
    if (!(st & done)) {
        select(kPageUser);
        throw ShubError(name() + ": the sensor hub did not finish (register " +
                        format_hex_byte(reg) + "; accelerometer off?)");
    }
}

// --- ShubMag ---

const ShubMagSpec& find_shub_mag(const std::string& chip, const std::string& row) {
    for (const auto& s : kShubMags)
        if (row == s.row) return s;
    throw DeviceError(chip + ": mag_bus=shub reads lis2mdl, lis3mdl or lis3mdl_1c, not mag=" +
                      (row.empty() ? std::string("none") : row));
}

ShubMag::ShubMag(std::string chip, const std::string& row, bool pullup)
    : chip_(std::move(chip)),
      entry_(&find_mag(find_shub_mag(chip_, row).row)),
      spec_(&find_shub_mag(chip_, row)),
      pullup_(pullup) {}

void ShubMag::open(bus::RegisterBus& host, double accel_hz, bool batch, const ShubSleep& sleep) {
    open_ = false;
    // Master registers to their defaults: an earlier user may have left slaves configured.
    host.write_u8(kFuncCfgAccess, kPageShub);
    host.write_u8(kMasterConfig, kMcRstMasterRegs);
    host.write_u8(kMasterConfig, 0x00);
    host.write_u8(kFuncCfgAccess, kPageUser);
    double mag_hz = 0;
    try {
        auto m = entry_->make(std::make_unique<ShubBus>(host, entry_->i2c_address, entry_->quirks,
                                                        accel_hz, pullup_, sleep));
        m->probe();
        mag_hz = m->odr_hz();
    } catch (const ShubError& e) {
        throw DeviceError(chip_ + " on " + host.name() + ": mag=" + entry_->name +
                          " not found on the sensor hub (SDx/SCx) at " +
                          format_hex_byte(entry_->i2c_address) + " (" + e.what() +
                          "); a magnetometer on the host's bus is mag_bus=host");
    }
    const std::uint8_t odr = shub_odr_code(mag_hz);
    shub_hz_ = kShubOdrHz[odr];
    // SLV0 reads the 6 output bytes every cycle; the LIS3MDL wants the sub-address MSB for that.
    const std::array<std::uint8_t, 3> slv0 = {
        static_cast<std::uint8_t>(entry_->i2c_address << 1 | 1),
        static_cast<std::uint8_t>(spec_->out_reg | entry_->quirks.burst_flag),
        static_cast<std::uint8_t>(odr << kShubOdrShift | (batch ? kSlvBatch : 0) | 6)};
    host.write_u8(kFuncCfgAccess, kPageShub);
    host.write(kSlv0Add, slv0);
    host.write_u8(kMasterConfig,
                  static_cast<std::uint8_t>(kMcMasterOn | (pullup_ ? kMcShubPuEn : 0)));
    host.write_u8(kFuncCfgAccess, kPageUser);
    open_ = true;
    set_host_odr(accel_hz);
}

void ShubMag::set_host_odr(double hz) {
    const double hub = std::min(hz, shub_hz_);
    every_ = static_cast<std::size_t>(std::max(1.0, std::floor(hz / hub + 1e-9)));
    since_ = 0;
}

void ShubMag::poll(bus::RegisterBus& host, std::vector<Sample>& out, std::size_t first_new) {
    if (!open_ || out.size() <= first_new) return;
    since_ += out.size() - first_new;
    if (since_ < every_) return;
    since_ = 0;
    if (host.read_u8(kStatusMasterMainpage) & kSmSlave0Nack) {
        ++errors_;  // the magnetometer stopped answering: the IMU sample goes without a field
        return;
    }
    std::array<std::uint8_t, 6> d{};
    host.write_u8(kFuncCfgAccess, kPageShub);
    host.read(kSensorHub1, d);
    host.write_u8(kFuncCfgAccess, kPageUser);
    out.back().mag = take_word(d.data());
    out.back().valid |= kHasMag;
}

Vec3d ShubMag::take_word(const std::uint8_t* p) {
    ++readings_;
    const double k = spec_->ut_per_lsb;
    return {le_i16(p) * k, le_i16(p + 2) * k, le_i16(p + 4) * k};
}

void ShubMag::add_stats(std::map<std::string, std::uint64_t>& s) const {
    s["mag_readings"] = readings_;
    s["mag_errors"] = errors_;
}

}  // namespace imud::chips::lsm6dsx
