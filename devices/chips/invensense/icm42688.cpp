// ICM-42688-P / ICM-42605 core; see icm42688.hpp.
#include "devices/chips/invensense/icm42688.hpp"

#include <algorithm>
#include <array>
#include <numbers>
#include <utility>

#include "devices/chips/companion_mag.hpp"
#include "devices/chips/invensense/icm42688_regs.hpp"
#include "devices/chips/invensense/icm42688_selftest.hpp"
#include "devices/chips/menu_index.hpp"
#include "devices/format_number.hpp"

namespace imud::chips {

const char* const kIcm426xxOptionKeys[] = {"fifo", "mag", "odr",       "accel_range", "gyro_range",
                                           "dlpf", "aaf", "self_test", nullptr};

namespace {

namespace ic = icm426xx;

constexpr int kIcmResetPolls = 20;
constexpr std::chrono::microseconds kIcmResetWait{1000};  // DEVICE_CONFIG: 1 ms after reset
constexpr std::chrono::microseconds kIcmModeWait{200};    // PWR_MGMT0: no writes for 200 µs

struct IcmVariant {
    std::uint8_t who_am_i;
    const char* name;
    bool has_aaf;  // the anti-alias filter registers of banks 1 and 2 (DS-000347 5.2)
};
constexpr IcmVariant kIcmVariants[] = {{kIcm42688WhoAmI, "icm42688", true},
                                       {kIcm42605WhoAmI, "icm42605", false}};

/// The `aaf` menu: the bandwidths of icm42688_regs.hpp, then "off".
std::vector<std::string> icm_aaf_menu() {
    std::vector<std::string> m;
    for (const auto& r : icm426xx::kAafRows) m.emplace_back(r.name);
    m.emplace_back("off");
    return m;
}

class Icm426xx final : public ChipDriver {
public:
    Icm426xx(ChipArgs args, std::uint8_t who, inv::InvTiming timing)
        : bus_(std::move(args.bus)),
          open_aux_(std::move(args.open_aux)),
          spi_(args.spi),
          timing_(std::move(timing)),
          expected_(who),
          found_(who),
          mag_(variant_name(who), option(args.options, "mag")) {
        if (!bus_) throw DeviceError(variant_name(who) + ": no register bus");
        if (!timing_.sleep) timing_.sleep = inv::default_timing().sleep;
        for (const auto& [k, v] : args.options) apply_option(k, v);
    }

    void probe() override {
        bus_->write_u8(ic::kRegBankSel, 0);  // the bank a previous user left is unknown
        bank_ = 0;
        check_identity();
        bus_->write_u8(ic::kDeviceConfig, ic::kSoftReset);
        timing_.sleep(kIcmResetWait);
        bank_ = 0;  // the reset selects bank 0
        for (int i = 0; (bus_->read_u8(ic::kIntStatus) & ic::kIntStatusResetDone) == 0; ++i) {
            if (i + 1 >= kIcmResetPolls)
                throw DeviceError(bus_->name() + ": " + model() + ": soft reset did not complete");
            timing_.sleep(kIcmResetWait);
        }
        wr(0, ic::kIntfConfig0,
           static_cast<std::uint8_t>(ic::kIntf0Reset |
                                     (spi_ ? ic::kIntf0SifsI2cDisable : ic::kIntf0SifsSpiDisable)));
        wr(0, ic::kIntConfig, ic::kInt1PushPullActiveHigh);
        wr(0, ic::kIntConfig1, 0x00);  // INT_ASYNC_RESET must be 0 for the INT pins (reg 0x64)
        wr(0, ic::kIntSource0, ic::kIntSrc0DrdyInt1 | ic::kIntSrc0FifoFullInt1);
        if (self_test_) run_self_test();
        write_config();
        write_aaf();
        wr(0, ic::kFifoConfig1, ic::kFifo1TempEn | ic::kFifo1GyroEn | ic::kFifo1AccelEn);
        wr(0, ic::kFifoConfig, fifo_ ? ic::kFifoModeStream : ic::kFifoModeBypass);
        flush_fifo();
        wr(0, ic::kPwrMgmt0, ic::kPwrGyroLn | ic::kPwrAccelLn);
        timing_.sleep(kIcmModeWait);
        mag_.open(open_aux_, spi_, bus_->name());
        mag_.set_host_odr(odr_hz());
        probed_ = true;
    }

    std::string model() const override { return variant_name(found_); }
    bool has_mag() const override { return mag_.present(); }
    double odr_hz() const override { return ic::kOdrHz[odr_]; }

    ChipReadResult read(std::vector<Sample>& out) override {
        const std::size_t first = out.size();
        ChipReadResult res = fifo_ ? read_fifo(out) : read_registers(out);
        res.samples = out.size() - first;
        mag_.poll(out, first);
        return res;
    }

    std::vector<ControlInfo> controls() const override {
        auto menu = [](const char* name, auto names, std::size_t def, const char* unit,
                       const char* doc) {
            return ControlInfo{.name = name,
                               .type = ControlInfo::Type::menu,
                               .unit = unit,
                               .menu = {names.begin(), names.end()},
                               .def = std::string(names[def]),
                               .doc = doc};
        };
        std::vector<ControlInfo> c = {
            menu("odr", ic::kOdrNames, kDefOdr, "Hz", "gyroscope and accelerometer output rate"),
            menu("accel_range", ic::kAccelRangeNames, kDefAccel, "g",
                 "accelerometer full scale (±)"),
            menu("gyro_range", ic::kGyroRangeNames, kDefGyro, "dps", "gyroscope full scale (±)"),
            menu("dlpf", ic::kFilterNames, kDefFilter, "",
                 "UI filter bandwidth divisor N: ODR/2, else max(400 Hz, ODR)/N"),
        };
        if (variant().has_aaf)
            c.push_back(menu("aaf", icm_aaf_menu(), kDefAaf, "Hz",
                             "anti-alias filter bandwidth, gyroscope and accelerometer"));
        return c;
    }

    ControlValue get_control(const std::string& name) const override {
        const ControlInfo c = find_control(controls(), name);
        if (c.name == "odr") return std::string(ic::kOdrNames[odr_]);
        if (c.name == "accel_range") return std::string(ic::kAccelRangeNames[accel_]);
        if (c.name == "gyro_range") return std::string(ic::kGyroRangeNames[gyro_]);
        if (c.name == "aaf") return icm_aaf_menu()[aaf_];
        return std::string(ic::kFilterNames[filter_]);
    }

    void set_control(const std::string& name, const ControlValue& value) override {
        const ControlInfo c = find_control(controls(), name);
        const auto v = std::get<std::string>(check_control_value(c, value));
        if (c.name == "odr") odr_ = menu_index(ic::kOdrNames, v);
        if (c.name == "accel_range") accel_ = menu_index(ic::kAccelRangeNames, v);
        if (c.name == "gyro_range") gyro_ = menu_index(ic::kGyroRangeNames, v);
        if (c.name == "dlpf") filter_ = menu_index(ic::kFilterNames, v);
        if (c.name == "aaf") {
            const auto m = icm_aaf_menu();
            aaf_ = static_cast<std::size_t>(std::find(m.begin(), m.end(), v) - m.begin());
        }
        if (!probed_) return;
        write_config();
        write_aaf();
        // Packets in the FIFO were scaled for the old setting: drop them.
        if (fifo_) flush_fifo();
        mag_.set_host_odr(odr_hz());
    }

    std::map<std::string, std::uint64_t> stats() const override {
        std::map<std::string, std::uint64_t> s = {{"fifo_overflows", fifo_overflows_},
                                                  {"fifo_bad_headers", bad_headers_},
                                                  {"invalid_packets", invalid_packets_},
                                                  {"not_ready", not_ready_},
                                                  {"whoami_mismatch", mismatch_ ? 1u : 0u}};
        if (self_test_) s["self_test"] = self_test_result_;
        mag_.add_stats(s);
        return s;
    }

    std::vector<std::string> take_warnings() override { return std::exchange(warnings_, {}); }

    /// The probe's self-test (self_test=1) at run time: measured, judged per axis, then the
    /// configuration again and an empty FIFO.
    SelfTestResult self_test() override {
        StRun st;
        try {
            wr(0, ic::kFifoConfig, ic::kFifoModeBypass);  // nothing piles up meanwhile
            st = st_measure();
        } catch (const DeviceError&) {
            wr(0, ic::kSelfTestConfig, 0);
            resume_streaming();
            throw;
        }
        resume_streaming();
        const auto r = ic::self_test_result(model(), st.off, st.on, st.acode, st.gcode);
        self_test_result_ = r.passed() ? 1 : 2;
        return r;
    }

private:
    static constexpr std::size_t kDefOdr = 3;     // 100 Hz
    static constexpr std::size_t kDefAccel = 1;   // ±4 g
    static constexpr std::size_t kDefGyro = 6;    // ±1000 dps
    static constexpr std::size_t kDefFilter = 1;  // max(400 Hz, ODR)/4: the reset value
    static constexpr std::size_t kDefAaf = 12;    // 585 Hz: the gyro's reset value
    static constexpr int kStSamples = 200;        // per mean, as TDK's procedure takes

    const IcmVariant& variant() const {
        for (const auto& v : kIcmVariants)
            if (v.who_am_i == found_) return v;
        return kIcmVariants[0];
    }

    static std::string variant_name(std::uint8_t who) {
        for (const auto& v : kIcmVariants)
            if (v.who_am_i == who) return v.name;
        return "icm426xx";
    }
    static std::string option(const std::map<std::string, std::string>& o, const char* key) {
        const auto it = o.find(key);
        return it == o.end() ? std::string() : it->second;
    }

    void apply_option(const std::string& key, const std::string& value) {
        if (key == "fifo") {
            if (value == "1" || value == "true")
                fifo_ = true;
            else if (value == "0" || value == "false")
                fifo_ = false;
            else
                throw DeviceError(model() + " option 'fifo': expected 0 or 1, got '" + value + "'");
        } else if (key == "odr" || key == "accel_range" || key == "gyro_range" || key == "dlpf" ||
                   key == "aaf") {
            set_control(key, value);
        } else if (key == "self_test") {
            if (value != "0" && value != "1")
                throw DeviceError(model() + " option 'self_test': expected 0 or 1, got '" + value +
                                  "'");
            self_test_ = value == "1";
        } else if (key != "mag") {  // mag: checked by CompanionMag
            throw DeviceError(model() + " option '" + key + "': unknown key");
        }
    }

    void check_identity() {
        const std::uint8_t who = bus_->read_u8(ic::kWhoAmI);
        if (who == expected_) return;
        for (const auto& v : kIcmVariants) {
            if (v.who_am_i != who) continue;
            warnings_.push_back("WHO_AM_I " + format_hex_byte(who) + " is " + v.name +
                                "; running as " + v.name);
            found_ = who;
            mismatch_ = true;
            return;
        }
        std::string known;
        for (const auto& v : kIcmVariants)
            known +=
                (known.empty() ? "" : ", ") + format_hex_byte(v.who_am_i) + " (" + v.name + ")";
        throw DeviceError(bus_->name() + ": found WHO_AM_I " + format_hex_byte(who) +
                          ", expected " + format_hex_byte(expected_) + " (" +
                          variant_name(expected_) + "); known: " + known);
    }

    void select_bank(std::uint8_t bank) {
        if (bank == bank_) return;
        bus_->write_u8(ic::kRegBankSel, bank);
        bank_ = bank;
    }
    void wr(std::uint8_t bank, std::uint8_t reg, std::uint8_t v) {
        select_bank(bank);
        bus_->write_u8(reg, v);
    }
    std::uint8_t rd(std::uint8_t bank, std::uint8_t reg) {
        select_bank(bank);
        return bus_->read_u8(reg);
    }

    void write_config() {
        const auto odr = ic::kOdrCode[odr_];
        wr(0, ic::kGyroConfig0, static_cast<std::uint8_t>((ic::kGyroFsCode[gyro_] << 5) | odr));
        wr(0, ic::kAccelConfig0, static_cast<std::uint8_t>((ic::kAccelFsCode[accel_] << 5) | odr));
        const auto bw = static_cast<std::uint8_t>(filter_);
        wr(0, ic::kGyroAccelConfig0, static_cast<std::uint8_t>((bw << 4) | bw));
    }

    /// The anti-alias filters (banks 1 and 2), the same bandwidth for gyro and accel; the bank
    /// goes back to 0 with the next bank-0 access.
    void write_aaf() {
        if (!variant().has_aaf) return;
        const bool off = aaf_ >= ic::kAafRows.size();
        const auto& r = ic::kAafRows[off ? kDefAaf : aaf_];
        const auto sq_lo = static_cast<std::uint8_t>(r.deltsqr & 0xff);
        const auto shift_sq_hi = static_cast<std::uint8_t>((r.bitshift << 4) | (r.deltsqr >> 8));
        wr(1, ic::kB1GyroConfigStatic2,
           static_cast<std::uint8_t>(ic::kGyroStatic2Reset | (off ? ic::kGyroAafDis : 0)));
        wr(1, ic::kB1GyroConfigStatic3, r.delt);
        wr(1, ic::kB1GyroConfigStatic4, sq_lo);
        wr(1, ic::kB1GyroConfigStatic5, shift_sq_hi);
        wr(2, ic::kB2AccelConfigStatic2,
           static_cast<std::uint8_t>((r.delt << 1) | (off ? ic::kAccelAafDis : 0)));
        wr(2, ic::kB2AccelConfigStatic3, sq_lo);
        wr(2, ic::kB2AccelConfigStatic4, shift_sq_hi);
    }

    /// Mean of kStSamples data-register sets (accel, gyro) [LSB], -32768 sets skipped.
    ic::StMeans st_average() {
        ic::StMeans sum{};
        int n = 0;
        for (int polls = 0; n < kStSamples && polls < 3 * kStSamples; ++polls) {
            if (rd(0, ic::kIntStatus) & ic::kIntStatusDataRdy) {
                std::array<std::uint8_t, 12> d{};
                bus_->read(ic::kAccelDataX1, d);
                std::array<std::int16_t, 6> v{};
                for (std::size_t i = 0; i < 6; ++i) v[i] = be_i16(&d[2 * i]);
                if (std::find(v.begin(), v.end(), ic::kDataInvalid) == v.end()) {
                    for (std::size_t i = 0; i < 6; ++i) sum[i] += v[i];
                    ++n;
                }
            }
            timing_.sleep(std::chrono::milliseconds(1));
        }
        if (n == 0) throw DeviceError(bus_->name() + ": " + model() + ": self-test: no data");
        for (auto& x : sum) x /= n;
        return sum;  // accel x y z, gyro x y z
    }

    /// TDK's self-test: gyro at ±250 dps, accel at ±2 g, 1 kHz, UI filter ODR/10; the mean output
    /// with and without the self-test force, against the factory response of the ST codes in
    /// banks 1 and 2. Leaves the sensors off; the normal configuration follows.
    struct StRun {
        ic::StMeans off, on;
        std::array<std::uint8_t, 3> gcode, acode;
    };

    void run_self_test() {
        const StRun st = st_measure();
        const std::string why = ic::self_test_verdict(st.off, st.on, st.acode, st.gcode);
        self_test_result_ = why.empty() ? 1 : 2;
        if (!why.empty())
            throw DeviceError(bus_->name() + ": " + model() + ": self-test failed:" + why);
    }

    /// The probe's tail after the self-test: configuration, FIFO, sensors on.
    void resume_streaming() {
        write_config();
        write_aaf();
        wr(0, ic::kFifoConfig1, ic::kFifo1TempEn | ic::kFifo1GyroEn | ic::kFifo1AccelEn);
        wr(0, ic::kFifoConfig, fifo_ ? ic::kFifoModeStream : ic::kFifoModeBypass);
        flush_fifo();
        rd(0, ic::kIntStatus);  // a FIFO_FULL of the self-test's time is not an overflow now
        wr(0, ic::kPwrMgmt0, ic::kPwrGyroLn | ic::kPwrAccelLn);
        timing_.sleep(kIcmModeWait);
    }

    StRun st_measure() {
        constexpr std::uint8_t kFs250Or2g = 3 << 5, kOdr1k = 6;
        wr(0, ic::kGyroConfig0, kFs250Or2g | kOdr1k);
        wr(0, ic::kAccelConfig0, kFs250Or2g | kOdr1k);
        wr(0, ic::kGyroAccelConfig0, 0x44);
        wr(0, ic::kPwrMgmt0, ic::kPwrGyroLn | ic::kPwrAccelLn);
        timing_.sleep(std::chrono::milliseconds(60));  // gyro start-up
        const auto off = st_average();
        wr(0, ic::kSelfTestConfig,
           ic::kSelfTestGyroAll | ic::kSelfTestAccelAll | ic::kSelfTestAccelPower);
        timing_.sleep(std::chrono::milliseconds(200));  // the oscillation settles
        const auto on = st_average();
        wr(0, ic::kSelfTestConfig, 0);
        wr(0, ic::kPwrMgmt0, 0);
        timing_.sleep(kIcmModeWait);
        StRun st{off, on, {}, {}};
        select_bank(1);
        bus_->read(ic::kB1XgStData, st.gcode);
        select_bank(2);
        bus_->read(ic::kB2XaStData, st.acode);
        return st;
    }

    void flush_fifo() { wr(0, ic::kSignalPathReset, ic::kFifoFlush); }

    double gyro_scale() const {
        return std::numbers::pi / 180.0 / ic::kGyroLsbPerDps[gyro_];  // rad/s per LSB
    }
    double accel_scale() const { return kStandardGravity / ic::kAccelLsbPerG[accel_]; }

    ChipReadResult read_fifo(std::vector<Sample>& out) {
        ChipReadResult res;
        if (rd(0, ic::kIntStatus) & ic::kIntStatusFifoFull) {
            // Stream mode kept writing over a full FIFO: packet boundaries are no longer known.
            flush_fifo();
            ++fifo_overflows_;
            res.fifo_overflow = true;
            return res;
        }
        std::array<std::uint8_t, 2> c{};
        select_bank(0);
        bus_->read(ic::kFifoCountH, c);
        const std::size_t count = std::min<std::size_t>(be_u16(c.data()), ic::kFifoBytes);
        const std::size_t n = count / ic::kPacket3Size;
        if (n == 0) return res;
        buf_.resize(n * ic::kPacket3Size);
        const std::size_t burst = std::max<std::size_t>(1, bus_->max_burst());
        for (std::size_t off = 0; off < buf_.size(); off += burst) {
            const std::size_t len = std::min(burst, buf_.size() - off);
            bus_->read(ic::kFifoData, {buf_.data() + off, len});
        }
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint8_t* p = &buf_[i * ic::kPacket3Size];
            const std::uint8_t h = p[0];
            if (h & ic::kHeaderMsg) break;  // empty: nothing more was written
            if ((h & (ic::kHeaderAccel | ic::kHeaderGyro | ic::kHeader20)) !=
                (ic::kHeaderAccel | ic::kHeaderGyro)) {
                ++bad_headers_;
                flush_fifo();
                break;
            }
            decode_packet(p, out);
        }
        return res;
    }

    void decode_packet(const std::uint8_t* p, std::vector<Sample>& out) {
        Sample s;
        const double as = accel_scale(), gs = gyro_scale();
        for (std::size_t k = 0; k < 3; ++k) {
            const std::int16_t a = be_i16(p + 1 + 2 * k);
            const std::int16_t g = be_i16(p + 7 + 2 * k);
            if (a == ic::kDataInvalid || g == ic::kDataInvalid) {
                ++invalid_packets_;
                return;
            }
            s.acc[k] = a * as;
            s.gyr[k] = g * gs;
        }
        s.temp_c = static_cast<std::int8_t>(p[13]) / ic::kTempFifoLsbPerC + ic::kTempOffsetC;
        s.valid = kHasGyr | kHasAcc | kHasTemp;
        out.push_back(s);
    }

    ChipReadResult read_registers(std::vector<Sample>& out) {
        ChipReadResult res;
        if (!(rd(0, ic::kIntStatus) & ic::kIntStatusDataRdy)) {
            ++not_ready_;
            return res;
        }
        std::array<std::uint8_t, 14> d{};
        bus_->read(ic::kTempData1, d);
        Sample s;
        const double as = accel_scale(), gs = gyro_scale();
        for (std::size_t k = 0; k < 3; ++k) {
            const std::int16_t a = be_i16(&d[2 + 2 * k]);
            const std::int16_t g = be_i16(&d[8 + 2 * k]);
            if (a == ic::kDataInvalid || g == ic::kDataInvalid) {
                ++invalid_packets_;
                return res;
            }
            s.acc[k] = a * as;
            s.gyr[k] = g * gs;
        }
        s.temp_c = be_i16(d.data()) / ic::kTempRegLsbPerC + ic::kTempOffsetC;
        s.valid = kHasGyr | kHasAcc | kHasTemp;
        out.push_back(s);
        return res;
    }

    std::unique_ptr<bus::RegisterBus> bus_;
    bus::AuxBusOpener open_aux_;
    bool spi_ = false;
    inv::InvTiming timing_;
    std::uint8_t expected_;
    std::uint8_t found_;
    CompanionMag mag_;
    bool fifo_ = true;
    bool probed_ = false;
    bool mismatch_ = false;
    std::uint8_t bank_ = 0xff;  // unknown until the probe writes it
    std::size_t odr_ = kDefOdr, accel_ = kDefAccel, gyro_ = kDefGyro, filter_ = kDefFilter;
    std::size_t aaf_ = kDefAaf;
    bool self_test_ = false;
    std::uint64_t self_test_result_ = 0;  // 1 passed, 2 failed
    std::vector<std::uint8_t> buf_;
    std::vector<std::string> warnings_;
    std::uint64_t fifo_overflows_ = 0, bad_headers_ = 0, invalid_packets_ = 0, not_ready_ = 0;
};

}  // namespace

std::unique_ptr<ChipDriver> make_icm426xx(ChipArgs args, std::uint8_t who, inv::InvTiming t) {
    return std::make_unique<Icm426xx>(std::move(args), who, std::move(t));
}
std::unique_ptr<ChipDriver> make_icm42688(ChipArgs args) {
    return make_icm426xx(std::move(args), kIcm42688WhoAmI, inv::default_timing());
}
std::unique_ptr<ChipDriver> make_icm42605(ChipArgs args) {
    return make_icm426xx(std::move(args), kIcm42605WhoAmI, inv::default_timing());
}

}  // namespace imud::chips
