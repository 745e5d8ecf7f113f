// LSM6DSO / LSM6DSOX / ISM330DHCX core; see lsm6dsx.hpp.
#include "devices/chips/st/lsm6dsx.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <numbers>
#include <optional>
#include <thread>
#include <utility>

#include "devices/byte_order.hpp"
#include "devices/chips/companion_mag.hpp"
#include "devices/chips/menu_index.hpp"
#include "devices/chips/st/lsm6dsx_regs.hpp"
#include "devices/chips/st/lsm6dsx_selftest.hpp"
#include "devices/chips/st/lsm6dsx_shub.hpp"
#include "devices/format_number.hpp"
#include "devices/units.hpp"

namespace imud::chips {

const char* const kLsm6dsxOptionKeys[] = {"fifo",        "mag",       "mag_bus",
                                          "shub_pullup", "odr",       "accel_range",
                                          "gyro_range",  "self_test", nullptr};

namespace {

namespace sx = lsm6dsx;

// × 1 ms: SW_RESET clears within 50 µs (CTRL3_C); the margin is for a chip played on i2c-stub.
constexpr int kSxResetPolls = 100;

struct SxVariant {
    const char* name;
    std::uint8_t who_am_i;
    bool has_4000dps;
};
constexpr SxVariant kSxVariants[] = {
    {"lsm6dso", sx::kWhoAmILsm6dso, false},
    {"lsm6dsox", sx::kWhoAmILsm6dso, false},
    {"ism330dhcx", sx::kWhoAmIIsm330dhcx, true},
};

class Lsm6dsx final : public ChipDriver {
public:
    Lsm6dsx(ChipArgs args, const SxVariant& v, sx::ShubSleep sleep)
        : bus_(std::move(args.bus)),
          open_aux_(std::move(args.open_aux)),
          spi_(args.spi),
          var_(&v),
          mag_(v.name, host_mag(v.name, args.options)),
          sleep_(std::move(sleep)) {
        if (!bus_) throw DeviceError(std::string(v.name) + ": no register bus");
        if (!sleep_) sleep_ = [](std::chrono::microseconds d) { std::this_thread::sleep_for(d); };
        for (const auto& [k, val] : args.options) apply_option(k, val);
        if (option(args.options, "mag_bus") == "shub")
            shub_.emplace(v.name, option(args.options, "mag"), shub_pullup_);
        else if (args.options.contains("shub_pullup"))
            throw DeviceError(std::string(v.name) +
                              " option 'shub_pullup': only with mag_bus=shub");
    }

    void probe() override {
        bus_->write_u8(sx::kFuncCfgAccess, 0x00);
        check_identity();
        bus_->write_u8(sx::kCtrl3C, sx::kCtrl3SwReset | sx::kCtrl3IfInc);
        for (int i = 0; bus_->read_u8(sx::kCtrl3C) & sx::kCtrl3SwReset; ++i) {
            if (i + 1 >= kSxResetPolls)
                throw DeviceError(bus_->name() + ": " + model() +
                                  ": CTRL3_C SW_RESET did not clear");
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        // BDU: a burst never mixes the halves of two samples; IF_INC: bursts auto-increment.
        bus_->write_u8(sx::kCtrl3C, sx::kCtrl3Bdu | sx::kCtrl3IfInc);
        if (spi_) bus_->write_u8(sx::kCtrl4C, sx::kCtrl4I2cDisable);
        bus_->write_u8(sx::kCtrl9Xl, sx::kCtrl9Reset | sx::kCtrl9Bit1);
        if (self_test_) {
            const std::string why = sx::run_self_test(*bus_, sleep_);
            self_test_result_ = why.empty() ? 1 : 2;
            if (!why.empty())
                throw DeviceError(bus_->name() + ": " + model() + ": self-test failed:" + why);
        }
        bus_->write_u8(sx::kInt1Ctrl, sx::kInt1DrdyG);
        apply();
        mag_.open(open_aux_, spi_, bus_->name());
        mag_.set_host_odr(odr_hz());
        if (shub_) {
            // The hub's one-shots take a few accelerometer periods each; the FIFO words of
            // that time are dropped by re-arming it.
            shub_->open(*bus_, odr_hz(), fifo_, sleep_);
            rearm_fifo();
        }
        probed_ = true;
    }

    std::string model() const override { return var_->name; }

    /// lsm6dsx_selftest.hpp at run time (as self_test=1 does at the probe), then the
    /// configuration again and a re-armed FIFO.
    SelfTestResult self_test() override {
        sx::StMeans off{}, on{};
        try {
            sx::measure_self_test(*bus_, sleep_, off, on);
        } catch (const DeviceError&) {
            bus_->write_u8(sx::kCtrl5C, 0x00);
            apply();
            throw;
        }
        apply();
        const SelfTestResult r = sx::self_test_result(model(), off, on);
        self_test_result_ = r.passed() ? 1 : 2;
        return r;
    }
    bool has_mag() const override { return mag_.present() || (shub_ && shub_->present()); }
    double odr_hz() const override { return sx::kOdrHz[odr_]; }

    ChipReadResult read(std::vector<Sample>& out) override {
        const std::size_t first = out.size();
        ChipReadResult res = fifo_ ? read_fifo(out) : read_registers(out);
        res.samples = out.size() - first;
        mag_.poll(out, first);
        if (shub_ && !fifo_) shub_->poll(*bus_, out, first);
        return res;
    }

    std::vector<ControlInfo> controls() const override {
        auto menu = [](const char* name, std::vector<std::string> items, std::string def,
                       const char* unit, const char* doc) {
            return ControlInfo{.name = name,
                               .type = ControlInfo::Type::menu,
                               .unit = unit,
                               .menu = std::move(items),
                               .def = std::move(def),
                               .doc = doc};
        };
        std::vector<std::string> gyro(sx::kGyroRangeNames.begin(), sx::kGyroRangeNames.end());
        if (!var_->has_4000dps) gyro.pop_back();
        return {
            menu("odr", {sx::kOdrNames.begin(), sx::kOdrNames.end()}, sx::kOdrNames[kDefOdr], "Hz",
                 "gyroscope and accelerometer output data rate"),
            menu("accel_range", {sx::kAccelRangeNames.begin(), sx::kAccelRangeNames.end()},
                 sx::kAccelRangeNames[kDefAccel], "g", "accelerometer full scale (±)"),
            menu("gyro_range", std::move(gyro), sx::kGyroRangeNames[kDefGyro], "dps",
                 "gyroscope full scale (±)"),
        };
    }

    ControlValue get_control(const std::string& name) const override {
        const ControlInfo c = find_control(controls(), name);
        if (c.name == "odr") return std::string(sx::kOdrNames[odr_]);
        if (c.name == "accel_range") return std::string(sx::kAccelRangeNames[accel_]);
        return std::string(sx::kGyroRangeNames[gyro_]);
    }

    void set_control(const std::string& name, const ControlValue& value) override {
        const ControlInfo c = find_control(controls(), name);
        const auto v = std::get<std::string>(check_control_value(c, value));
        if (c.name == "odr") odr_ = menu_index(sx::kOdrNames, v);
        if (c.name == "accel_range") accel_ = menu_index(sx::kAccelRangeNames, v);
        if (c.name == "gyro_range") gyro_ = menu_index(sx::kGyroRangeNames, v);
        if (!probed_) return;
        apply();
        mag_.set_host_odr(odr_hz());
        if (shub_) shub_->set_host_odr(odr_hz());
    }

    std::map<std::string, std::uint64_t> stats() const override {
        std::map<std::string, std::uint64_t> s = {{"fifo_overflows", fifo_overflows_},
                                                  {"fifo_unpaired", unpaired_},
                                                  {"fifo_other_tags", other_tags_},
                                                  {"not_ready", not_ready_},
                                                  {"whoami_mismatch", mismatch_ ? 1u : 0u}};
        if (self_test_) s["self_test"] = self_test_result_;
        mag_.add_stats(s);
        if (shub_) shub_->add_stats(s);
        return s;
    }

    std::vector<std::string> take_warnings() override { return std::exchange(warnings_, {}); }

private:
    static constexpr std::size_t kDefOdr = 3;    // 104 Hz
    static constexpr std::size_t kDefAccel = 1;  // ±4 g
    static constexpr std::size_t kDefGyro = 2;   // ±500 dps

    static std::string option(const std::map<std::string, std::string>& o, const char* key) {
        const auto it = o.find(key);
        return it == o.end() ? std::string() : it->second;
    }
    /// The `mag=` row for CompanionMag: none when the magnetometer sits behind the hub.
    static std::string host_mag(const char* chip, const std::map<std::string, std::string>& o) {
        const std::string bus = option(o, "mag_bus");
        if (bus.empty() || bus == "host") return option(o, "mag");
        if (bus == "shub") return "none";
        throw DeviceError(std::string(chip) + " option 'mag_bus': expected host or shub, got '" +
                          bus + "'");
    }

    void apply_option(const std::string& key, const std::string& value) {
        if (key == "fifo") {
            if (value == "1" || value == "true")
                fifo_ = true;
            else if (value == "0" || value == "false")
                fifo_ = false;
            else
                throw DeviceError(model() + " option 'fifo': expected 0 or 1, got '" + value + "'");
        } else if (key == "odr" || key == "accel_range" || key == "gyro_range") {
            set_control(key, value);
        } else if (key == "self_test") {
            if (value != "0" && value != "1")
                throw DeviceError(model() + " option 'self_test': expected 0 or 1, got '" + value +
                                  "'");
            self_test_ = value == "1";
        } else if (key == "shub_pullup") {
            if (value != "0" && value != "1")
                throw DeviceError(model() + " option 'shub_pullup': expected 0 or 1, got '" +
                                  value + "'");
            shub_pullup_ = value == "1";
        } else if (key != "mag" && key != "mag_bus") {
            throw DeviceError(model() + " option '" + key + "': unknown key");
        }
    }

    void check_identity() {
        const std::uint8_t who = bus_->read_u8(sx::kWhoAmI);
        if (who == var_->who_am_i) return;
        for (const auto& v : kSxVariants) {
            if (v.who_am_i != who) continue;
            warnings_.push_back("WHO_AM_I " + format_hex_byte(who) + " is " + v.name +
                                "; running as " + v.name);
            var_ = &v;
            mismatch_ = true;
            if (gyro_ == sx::kGyroRangeNames.size() - 1 && !v.has_4000dps) {
                gyro_ = sx::kGyroRangeNames.size() - 2;
                warnings_.push_back(std::string(v.name) + " has no ±4000 dps; using ±2000");
            }
            return;
        }
        throw DeviceError(bus_->name() + ": found WHO_AM_I " + format_hex_byte(who) +
                          ", expected " + format_hex_byte(var_->who_am_i) + " (" + var_->name +
                          "); known: 0x6c (lsm6dso, lsm6dsox), 0x6b (ism330dhcx)");
    }

    /// Rates, ranges and the FIFO; re-arming through bypass empties the FIFO, so no word
    /// taken at the old scale is read with the new one.
    void apply() {
        const auto code = static_cast<std::uint8_t>(odr_ + 1);
        bus_->write_u8(sx::kCtrl1Xl,
                       static_cast<std::uint8_t>((code << 4) | (sx::kAccelFsCode[accel_] << 2)));
        bus_->write_u8(sx::kCtrl2G,
                       static_cast<std::uint8_t>((code << 4) | sx::kGyroFsBits[gyro_]));
        bus_->write_u8(sx::kFifoCtrl3, static_cast<std::uint8_t>((code << 4) | code));
        rearm_fifo();
    }

    void rearm_fifo() {
        bus_->write_u8(sx::kFifoCtrl4, sx::kFifoModeBypass);
        pending_gyr_.reset();
        pending_acc_.reset();
        pending_mag_.reset();
        if (fifo_) bus_->write_u8(sx::kFifoCtrl4, sx::kOdrTBatch12_5 | sx::kFifoModeContinuous);
    }

    double gyro_scale() const {
        return sx::kGyroMdpsPerLsb[gyro_] * 1e-3 * std::numbers::pi / 180.0;
    }
    double accel_scale() const { return sx::kAccelMgPerLsb[accel_] * 1e-3 * kStandardGravity; }

    static Vec3d vec(const std::uint8_t* p, double k) {
        return {le_i16(p) * k, le_i16(p + 2) * k, le_i16(p + 4) * k};
    }

    ChipReadResult read_fifo(std::vector<Sample>& out) {
        ChipReadResult res;
        std::array<std::uint8_t, 2> st{};
        bus_->read(sx::kFifoStatus1, st);
        if (st[1] & sx::kStatus2OvrLatched) {
            // Continuous mode overwrote the oldest words: samples were lost, the words left
            // are whole and still read.
            res.fifo_overflow = true;
            ++fifo_overflows_;
        }
        const std::size_t n =
            std::min<std::size_t>(((st[1] & sx::kStatus2DiffMask) << 8) | st[0], sx::kFifoWords);
        if (n == 0) return res;
        buf_.resize(n * sx::kWordSize);
        const std::size_t per = std::max<std::size_t>(1, bus_->max_burst() / sx::kWordSize);
        for (std::size_t w = 0; w < n; w += per) {
            const std::size_t k = std::min(per, n - w);
            bus_->read(sx::kFifoDataOutTag, {buf_.data() + w * sx::kWordSize, k * sx::kWordSize});
        }
        for (std::size_t w = 0; w < n; ++w) take_word(&buf_[w * sx::kWordSize], out);
        return res;
    }

    void take_word(const std::uint8_t* p, std::vector<Sample>& out) {
        const std::uint8_t tag = p[0] >> sx::kTagShift;
        if (tag == sx::kTagGyro) {
            if (pending_gyr_) ++unpaired_;
            pending_gyr_ = vec(p + 1, gyro_scale());
        } else if (tag == sx::kTagAccel) {
            if (pending_acc_) ++unpaired_;
            pending_acc_ = vec(p + 1, accel_scale());
        } else if (tag == sx::kTagTemp) {
            temp_c_ = le_i16(p + 1) / sx::kTempLsbPerC + sx::kTempOffsetC;
            return;
        } else if (shub_ && tag == sx::kTagShubSlave0) {
            pending_mag_ = shub_->take_word(p + 1);  // goes on the next sample, as temperature
            return;
        } else if (shub_ && tag == sx::kTagShubNack) {
            shub_->count_nack();
            return;
        } else {
            ++other_tags_;
            return;
        }
        if (!pending_gyr_ || !pending_acc_) return;
        Sample s;
        s.gyr = *pending_gyr_;
        s.acc = *pending_acc_;
        s.valid = kHasGyr | kHasAcc;
        if (temp_c_) {
            s.temp_c = *temp_c_;
            s.valid |= kHasTemp;
            temp_c_.reset();
        }
        if (pending_mag_) {
            s.mag = *pending_mag_;
            s.valid |= kHasMag;
            pending_mag_.reset();
        }
        pending_gyr_.reset();
        pending_acc_.reset();
        out.push_back(s);
    }

    ChipReadResult read_registers(std::vector<Sample>& out) {
        ChipReadResult res;
        if (!(bus_->read_u8(sx::kStatusReg) & sx::kStatusGda)) {
            ++not_ready_;
            return res;
        }
        std::array<std::uint8_t, 14> d{};
        bus_->read(sx::kOutTempL, d);
        Sample s;
        s.gyr = vec(&d[2], gyro_scale());
        s.acc = vec(&d[8], accel_scale());
        s.temp_c = le_i16(d.data()) / sx::kTempLsbPerC + sx::kTempOffsetC;
        s.valid = kHasGyr | kHasAcc | kHasTemp;
        out.push_back(s);
        return res;
    }

    std::unique_ptr<bus::RegisterBus> bus_;
    bus::AuxBusOpener open_aux_;
    bool spi_ = false;
    const SxVariant* var_;
    CompanionMag mag_;
    sx::ShubSleep sleep_;
    std::optional<sx::ShubMag> shub_;
    bool shub_pullup_ = false;
    bool self_test_ = false;
    std::uint64_t self_test_result_ = 0;  // 1 passed, 2 failed
    bool fifo_ = true;
    bool probed_ = false;
    bool mismatch_ = false;
    std::size_t odr_ = kDefOdr, accel_ = kDefAccel, gyro_ = kDefGyro;
    std::vector<std::uint8_t> buf_;
    std::optional<Vec3d> pending_gyr_, pending_acc_, pending_mag_;
    std::optional<double> temp_c_;
    std::vector<std::string> warnings_;
    std::uint64_t fifo_overflows_ = 0, unpaired_ = 0, other_tags_ = 0, not_ready_ = 0;
};

}  // namespace

std::unique_ptr<ChipDriver> make_lsm6dso(ChipArgs args) {
    return std::make_unique<Lsm6dsx>(std::move(args), kSxVariants[0], nullptr);
}
std::unique_ptr<ChipDriver> make_lsm6dsox(ChipArgs args) {
    return std::make_unique<Lsm6dsx>(std::move(args), kSxVariants[1], nullptr);
}
std::unique_ptr<ChipDriver> make_ism330dhcx(ChipArgs args) {
    return std::make_unique<Lsm6dsx>(std::move(args), kSxVariants[2], nullptr);
}
std::unique_ptr<ChipDriver> make_lsm6dsx(ChipArgs args, const std::string& variant,
                                         std::function<void(std::chrono::microseconds)> sleep) {
    for (const auto& v : kSxVariants)
        if (variant == v.name)
            return std::make_unique<Lsm6dsx>(std::move(args), v, std::move(sleep));
    throw DeviceError("unknown LSM6DSO-family variant '" + variant + "'");
}

}  // namespace imud::chips
