// ST LSM9DS1 core: identity, reset, configuration, FIFO and data registers, scaling.
#include "devices/chips/st/lsm9ds1.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <numbers>
#include <thread>

#include "devices/byte_order.hpp"
#include "devices/chips/menu_index.hpp"
#include "devices/chips/st/lsm9ds1_regs.hpp"
#include "devices/chips/st/lsm9ds1_selftest.hpp"
#include "devices/format_number.hpp"
#include "devices/units.hpp"

namespace imud::chips {

const char* const kLsm9ds1OptionKeys[] = {"ag_addr",   "mag_addr",    "fifo",
                                          "odr",       "accel_range", "gyro_range",
                                          "mag_range", "mag_odr",     nullptr};

namespace {

namespace r = lsm9ds1;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kMicroteslaPerMilligauss = 0.1;  // 1 gauss = 100 µT
constexpr int kResetPolls = 20;  // × 1 ms: the reset bits self-clear (CTRL_REG8, CTRL_REG2_M)

template <std::size_t N>
std::vector<std::string> menu_of(const std::array<const char*, N>& names) {
    return {names.begin(), names.end()};
}

/// The indices into the lsm9ds1_regs.hpp menus that are configured now.
struct Config {
    std::size_t odr = 2;        // 119 Hz
    std::size_t accel = 1;      // ±4 g
    std::size_t gyro = 1;       // ±500 dps
    std::size_t mag_range = 0;  // ±4 gauss
    std::size_t mag_odr = 6;    // 40 Hz
};

std::uint8_t parse_addr(const std::map<std::string, std::string>& opts, const char* key,
                        std::uint8_t def, std::uint8_t a, std::uint8_t b) {
    const auto it = opts.find(key);
    if (it == opts.end()) return def;
    const std::string& s = it->second;
    std::size_t used = 0;
    unsigned long v = 0;
    try {
        v = std::stoul(s, &used, 16);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != s.size() || s.empty() || (v != a && v != b))
        throw DeviceError("lsm9ds1: option " + std::string(key) + "=" + s + ": expected " +
                          format_hex_byte(a) + " or " + format_hex_byte(b));
    return static_cast<std::uint8_t>(v);
}

bool parse_fifo(const std::map<std::string, std::string>& opts) {
    const auto it = opts.find("fifo");
    if (it == opts.end()) return true;
    const std::string& s = it->second;
    if (s == "1" || s == "true" || s == "on") return true;
    if (s == "0" || s == "false" || s == "off") return false;
    throw DeviceError("lsm9ds1: option fifo=" + s + ": expected 0 or 1");
}

class Lsm9ds1 final : public ChipDriver {
public:
    Lsm9ds1(ChipArgs args, std::function<void(std::chrono::microseconds)> sleep)
        : ag_(std::move(args.bus)),
          open_aux_(std::move(args.open_aux)),
          spi_(args.spi),
          sleep_(std::move(sleep)) {
        if (!ag_) throw DeviceError("lsm9ds1: no bus");
        const auto& o = args.options;
        if (spi_ && (o.count("ag_addr") || o.count("mag_addr")))
            throw DeviceError("lsm9ds1 on " + ag_->name() +
                              ": ag_addr and mag_addr apply to I2C only (SPI uses aux=)");
        ag_addr_ = parse_addr(o, "ag_addr", 0, r::kAgAddrLow, r::kAgAddrHigh);
        mag_addr_ = parse_addr(o, "mag_addr", r::kMagAddrHigh, r::kMagAddrLow, r::kMagAddrHigh);
        fifo_ = parse_fifo(o);
        // Initial control values from the URI go through the same checks as ?SET.
        for (const char* key : {"odr", "accel_range", "gyro_range", "mag_range", "mag_odr"}) {
            const auto it = o.find(key);
            if (it != o.end()) select(key, it->second);
        }
    }

    void probe() override {
        open_buses();
        if (spi_) {
            // In 4-wire SPI the magnetometer has been seen to answer reads only after
            // CTRL_REG3_M was written once, even with its reset value (SIM = 0, 4-wire; ST
            // community, "LSM9DS1 SPI only write"); write it, I2C off and powered down.
            mag_->write_u8(r::kCtrlReg3M, r::kCtrl3MI2cDisable | r::kCtrl3MReset);
        }
        const std::uint8_t who_ag = ag_->read_u8(r::kWhoAmI);
        const std::uint8_t who_m = mag_->read_u8(r::kWhoAmIM);
        if (who_ag != r::kWhoAmIValue || who_m != r::kWhoAmIMValue)
            throw DeviceError("lsm9ds1: not an LSM9DS1: WHO_AM_I on " + ag_->name() + " reads " +
                              format_hex_byte(who_ag) + " (expected " +
                              format_hex_byte(r::kWhoAmIValue) + "), WHO_AM_I_M on " +
                              mag_->name() + " reads " + format_hex_byte(who_m) + " (expected " +
                              format_hex_byte(r::kWhoAmIMValue) + ")");
        // Software resets (CTRL_REG8 SW_RESET keeping IF_ADD_INC, CTRL_REG2_M SOFT_RST): both
        // bits clear themselves when the registers are back at their defaults.
        ag_->write_u8(r::kCtrlReg8, r::kCtrl8SwReset | r::kCtrl8IfAddInc);
        wait_clear(*ag_, r::kCtrlReg8, r::kCtrl8SwReset, "CTRL_REG8 SW_RESET");
        mag_->write_u8(r::kCtrlReg2M, r::kCtrl2MSoftRst);
        wait_clear(*mag_, r::kCtrlReg2M, r::kCtrl2MSoftRst, "CTRL_REG2_M SOFT_RST");

        // BDU so a burst never mixes the halves of two samples (CTRL_REG8); on SPI the I2C
        // block is switched off so SDA noise cannot reach it (CTRL_REG9, CTRL_REG3_M).
        ag_->write_u8(r::kCtrlReg8, r::kCtrl8Bdu | r::kCtrl8IfAddInc);
        ag_->write_u8(r::kCtrlReg9, static_cast<std::uint8_t>((spi_ ? r::kCtrl9I2cDisable : 0) |
                                                              (fifo_ ? r::kCtrl9FifoEn : 0)));
        // Gyro data-ready on INT1_A/G (active high, push-pull: CTRL_REG8 defaults) for a
        // drdy= line; it falls again once the new data has been read.
        ag_->write_u8(r::kInt1Ctrl, r::kInt1DrdyG);
        apply_ag();
        mag_->write_u8(r::kCtrlReg2M, mag_fs_bits());
        mag_->write_u8(r::kCtrlReg4M, r::kCtrl4MOmzUltraHigh);
        mag_->write_u8(r::kCtrlReg5M, r::kCtrl5MBdu);
        mag_->write_u8(r::kCtrlReg1M, mag_ctrl1());
        mag_->write_u8(r::kCtrlReg3M, static_cast<std::uint8_t>((spi_ ? r::kCtrl3MI2cDisable : 0) |
                                                                r::kCtrl3MContinuous));
        probed_ = true;
    }

    std::string model() const override { return "lsm9ds1"; }

    /// lsm9ds1_selftest.hpp on the accelerometer/gyroscope; then the configuration again.
    SelfTestResult self_test() override {
        try {
            SelfTestResult r = lsm9ds1::run_lsm9ds1_self_test(*ag_, sleep_);
            apply_ag();
            return r;
        } catch (const DeviceError&) {
            ag_->write_u8(r::kCtrlReg10, 0);
            apply_ag();
            throw;
        }
    }
    bool has_mag() const override { return true; }
    double odr_hz() const override { return r::kOdrHz[cfg_.odr]; }

    ChipReadResult read(std::vector<Sample>& out) override {
        ChipReadResult res;
        const std::size_t first = out.size();
        if (fifo_) {
            const std::uint8_t src = ag_->read_u8(r::kFifoSrc);
            // FSS counts 0..32; anything above the depth is not a count the chip can hold.
            const std::size_t n = std::min<std::size_t>(src & r::kFifoSrcFssMask, r::kFifoDepth);
            if (src & r::kFifoSrcOvrn) {
                res.fifo_overflow = true;
                ++fifo_overflows_;
            }
            for (std::size_t i = 0; i < n; ++i) out.push_back(read_level());
        } else {
            const std::uint8_t st = ag_->read_u8(r::kStatusReg);
            if (st & (r::kStatusGda | r::kStatusXlda)) out.push_back(read_level());
        }
        res.samples = out.size() - first;
        if (res.samples == 0) return res;
        Sample& last = out.back();
        std::array<std::uint8_t, 2> t{};
        ag_->read(r::kOutTempL, t);
        last.temp_c = r::kTempOffsetC + le_i16(t.data()) / r::kTempLsbPerC;
        last.valid |= kHasTemp;
        try {
            read_mag(last);
        } catch (const bus::BusError&) {
            ++mag_errors_;  // a magnetometer that stops answering must not stop the IMU
        }
        return res;
    }

    std::vector<ControlInfo> controls() const override {
        auto menu = [](const char* name, std::vector<std::string> items, std::string def,
                       const char* unit, const char* doc) {
            // Built in one go, not assigned member by member: GCC 12 -O2 falsely warns
            // (-Wrestrict, GCC bug 105329) on the inlined `c.unit = "g"` of a short string.
            return ControlInfo{.name = name,
                               .type = ControlInfo::Type::menu,
                               .unit = unit,
                               .menu = std::move(items),
                               .def = std::move(def),
                               .doc = doc};
        };
        const Config d;
        return {
            menu("odr", menu_of(r::kOdrNames), r::kOdrNames[d.odr], "Hz",
                 "gyroscope and accelerometer output data rate"),
            menu("accel_range", menu_of(r::kAccelRangeNames), r::kAccelRangeNames[d.accel], "g",
                 "accelerometer full scale (±)"),
            menu("gyro_range", menu_of(r::kGyroRangeNames), r::kGyroRangeNames[d.gyro], "dps",
                 "gyroscope full scale (±)"),
            menu("mag_range", menu_of(r::kMagRangeNames), r::kMagRangeNames[d.mag_range], "gauss",
                 "magnetometer full scale (±; 1 gauss = 100 µT)"),
            menu("mag_odr", menu_of(r::kMagOdrNames), r::kMagOdrNames[d.mag_odr], "Hz",
                 "magnetometer output data rate"),
        };
    }

    ControlValue get_control(const std::string& name) const override {
        const ControlInfo c = find_control(controls(), name);
        if (c.name == "odr") return std::string(r::kOdrNames[cfg_.odr]);
        if (c.name == "accel_range") return std::string(r::kAccelRangeNames[cfg_.accel]);
        if (c.name == "gyro_range") return std::string(r::kGyroRangeNames[cfg_.gyro]);
        if (c.name == "mag_range") return std::string(r::kMagRangeNames[cfg_.mag_range]);
        return std::string(r::kMagOdrNames[cfg_.mag_odr]);
    }

    void set_control(const std::string& name, const ControlValue& value) override {
        const ControlInfo c = find_control(controls(), name);
        select(c.name, std::get<std::string>(check_control_value(c, value)));
        if (!probed_) return;
        if (c.name == "mag_range") {
            mag_->write_u8(r::kCtrlReg2M, mag_fs_bits());
        } else if (c.name == "mag_odr") {
            mag_->write_u8(r::kCtrlReg1M, mag_ctrl1());
        } else {
            apply_ag();
        }
    }

    std::map<std::string, std::uint64_t> stats() const override {
        return {{"fifo_overflows", fifo_overflows_},
                {"mag_overruns", mag_overruns_},
                {"mag_errors", mag_errors_}};
    }

private:
    void open_buses() {
        if (mag_) return;
        if (!open_aux_)
            throw DeviceError("lsm9ds1 on " + ag_->name() +
                              ": no way to reach the magnetometer (on SPI give aux=)");
        if (ag_addr_ != 0) ag_ = open_aux_(ag_addr_, kLsm9ds1AgI2cQuirks);
        mag_ = open_aux_(mag_addr_, spi_ ? kLsm9ds1MagSpiQuirks : kLsm9ds1MagI2cQuirks);
        if (!ag_ || !mag_) throw DeviceError("lsm9ds1: the aux bus opener returned no bus");
    }

    static void wait_clear(bus::RegisterBus& b, std::uint8_t reg, std::uint8_t bit,
                           const char* what) {
        for (int i = 0; i < kResetPolls; ++i) {
            if ((b.read_u8(reg) & bit) == 0) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        throw DeviceError("lsm9ds1 on " + b.name() + ": " + what + " did not clear");
    }

    void select(const std::string& name, const std::string& v) {
        if (name == "odr" || name == "accel_range" || name == "gyro_range" || name == "mag_range" ||
            name == "mag_odr") {
            const ControlInfo c = find_control(controls(), name);
            check_control_value(c, v);  // DeviceError naming the control and the choices
        }
        if (name == "odr") cfg_.odr = menu_index(r::kOdrNames, v);
        if (name == "accel_range") cfg_.accel = menu_index(r::kAccelRangeNames, v);
        if (name == "gyro_range") cfg_.gyro = menu_index(r::kGyroRangeNames, v);
        if (name == "mag_range") cfg_.mag_range = menu_index(r::kMagRangeNames, v);
        if (name == "mag_odr") cfg_.mag_odr = menu_index(r::kMagOdrNames, v);
    }

    /// CTRL_REG1_G, CTRL_REG6_XL and a FIFO re-arm: going through bypass empties the FIFO
    /// (3.5.2), so no sample taken at the old rate or scale is read with the new scale.
    void apply_ag() {
        const auto odr = static_cast<unsigned>(cfg_.odr + 1);
        ag_->write_u8(r::kCtrlReg1G,
                      static_cast<std::uint8_t>((odr << 5) | (r::kGyroFsCode[cfg_.gyro] << 3)));
        ag_->write_u8(r::kCtrlReg6Xl,
                      static_cast<std::uint8_t>((r::kOdrXlCode[cfg_.odr] << 5) |
                                                (r::kAccelFsCode[cfg_.accel] << 3)));
        ag_->write_u8(r::kFifoCtrl, r::kFifoModeBypass);
        if (fifo_) ag_->write_u8(r::kFifoCtrl, r::kFifoModeContinuous);
    }

    std::uint8_t mag_ctrl1() const {
        return static_cast<std::uint8_t>(r::kCtrl1MTempComp | r::kCtrl1MOmUltraHigh |
                                         (cfg_.mag_odr << 2));
    }
    std::uint8_t mag_fs_bits() const { return static_cast<std::uint8_t>(cfg_.mag_range << 5); }

    /// One FIFO level (or the data registers): gyro burst, then accel burst. Reading up to
    /// OUT_Z_H_XL is what moves the FIFO on to the next level.
    Sample read_level() {
        std::array<std::uint8_t, 6> g{}, a{};
        ag_->read(r::kOutXLG, g);
        ag_->read(r::kOutXLXl, a);
        const double gs = r::kGyroMdpsPerLsb[cfg_.gyro] * 1e-3 * kRadPerDeg;
        const double as = r::kAccelMgPerLsb[cfg_.accel] * 1e-3 * kStandardGravity;
        Sample s;
        for (std::size_t i = 0; i < 3; ++i) {
            s.gyr[i] = le_i16(&g[2 * i]) * gs;
            s.acc[i] = le_i16(&a[2 * i]) * as;
        }
        s.valid = kHasGyr | kHasAcc;
        return s;
    }

    void read_mag(Sample& s) {
        const std::uint8_t st = mag_->read_u8(r::kStatusRegM);
        if (st & r::kStatusMZyxor) ++mag_overruns_;
        if (!(st & r::kStatusMZyxda)) return;
        std::array<std::uint8_t, 6> m{};
        mag_->read(r::kOutXLM, m);  // the aux bus adds the auto-increment flag (5.1.1, 5.3)
        const double k = r::kMagMgaussPerLsb[cfg_.mag_range] * kMicroteslaPerMilligauss;
        // Magnetometer X is opposite to the A/G X (Figure 1); Y and Z agree.
        s.mag = {-le_i16(&m[0]) * k, le_i16(&m[2]) * k, le_i16(&m[4]) * k};
        s.valid |= kHasMag;
    }

    std::unique_ptr<bus::RegisterBus> ag_;
    std::unique_ptr<bus::RegisterBus> mag_;
    bus::AuxBusOpener open_aux_;
    bool spi_ = false;
    std::function<void(std::chrono::microseconds)> sleep_;
    std::uint8_t ag_addr_ = 0;  // 0: the bus the backend opened
    std::uint8_t mag_addr_ = r::kMagAddrHigh;
    bool fifo_ = true;
    bool probed_ = false;
    Config cfg_;
    std::uint64_t fifo_overflows_ = 0;
    std::uint64_t mag_overruns_ = 0;
    std::uint64_t mag_errors_ = 0;
};

}  // namespace

std::unique_ptr<ChipDriver> make_lsm9ds1(ChipArgs args) {
    return make_lsm9ds1(std::move(args),
                        [](std::chrono::microseconds d) { std::this_thread::sleep_for(d); });
}

std::unique_ptr<ChipDriver> make_lsm9ds1(ChipArgs args,
                                         std::function<void(std::chrono::microseconds)> sleep) {
    return std::make_unique<Lsm9ds1>(std::move(args), std::move(sleep));
}

}  // namespace imud::chips
