// BNO055 core: identity, CONFIG-mode setup, profile restore, one burst per read.
#include "devices/chips/bosch/bno055.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>
#include <utility>

#include "devices/byte_order.hpp"
#include "devices/chips/bosch/bno055_regs.hpp"
#include "devices/format_number.hpp"

namespace imud::chips {

const char* const kBno055OptionKeys[] = {"mode", nullptr};

namespace {

namespace b = bno055;

constexpr const char* kProfilePrefix = "bno055-calib:";
constexpr std::array<const char*, 2> kModeNames{"amg", "ndof"};
constexpr std::array<std::uint8_t, 2> kModeValues{b::kModeAmg, b::kModeNdof};

std::size_t bno_mode_index(const std::string& v) {
    for (std::size_t i = 0; i < kModeNames.size(); ++i)
        if (v == kModeNames[i]) return i;
    throw DeviceError("bno055: mode: expected amg or ndof, got '" + v + "'");
}

void bno_sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

class Bno055 final : public ChipDriver {
public:
    explicit Bno055(ChipArgs args) : bus_(std::move(args.bus)) {
        if (!bus_) throw DeviceError("bno055: no bus");
        if (args.spi) throw DeviceError("bno055: the chip has no SPI interface (I2C or UART)");
        if (auto it = args.options.find("mode"); it != args.options.end())
            mode_ = bno_mode_index(it->second);
    }

    void probe() override {
        bus_->write_u8(b::kPageId, 0);  // a previous user may have left page 1 selected
        std::array<std::uint8_t, 4> id{};
        bus_->read(b::kChipId, id);
        if (id[0] != b::kChipIdValue)
            throw DeviceError("bno055 on " + bus_->name() + ": CHIP_ID 0x00 reads " +
                              format_hex_byte(id[0]) + " (expected 0xa0)");
        check_sub_ids(id);
        check_self_test(bus_->read_u8(b::kStResult));
        set_mode(b::kModeConfig);
        bus_->write_u8(b::kPwrMode, b::kPwrNormal);
        bus_->write_u8(b::kSysTrigger, 0x00);  // internal oscillator, no self-test or reset
        bus_->write_u8(b::kUnitSel, b::kUnitSelGyrRps);
        if (have_profile_) bus_->write(b::kCalibData, profile_);  // CONFIG mode only
        set_mode(kModeValues[mode_]);
        probed_ = true;
        last_full_ = false;
    }

    std::string model() const override { return "bno055"; }
    bool has_mag() const override { return true; }
    double odr_hz() const override { return b::kOdrHz; }

    ChipReadResult read(std::vector<Sample>& out) override {
        std::array<std::uint8_t, b::kBurstLen> d{};
        // In pieces the bus takes whole (SMBus: 32 bytes; the UART protocol: 128).
        const std::size_t step = std::max<std::size_t>(1, bus_->max_burst());
        for (std::size_t i = 0; i < d.size(); i += step)
            bus_->read(static_cast<std::uint8_t>(b::kBurstFirst + i),
                       std::span(d).subspan(i, std::min(step, d.size() - i)));
        const auto at = [&](std::uint8_t reg) { return &d[reg - b::kBurstFirst]; };
        Sample s;
        for (std::size_t i = 0; i < 3; ++i) {
            s.acc[i] = le_i16(at(b::kAccData) + 2 * i) / b::kAccLsbPerMs2;
            s.mag[i] = le_i16(at(b::kMagData) + 2 * i) / b::kMagLsbPerUt;
            s.gyr[i] = le_i16(at(b::kGyrData) + 2 * i) / b::kGyrLsbPerRps;
        }
        s.temp_c = static_cast<std::int8_t>(*at(b::kTemp));
        s.valid = kHasGyr | kHasAcc | kHasTemp;
        if (!std::equal(last_mag_.begin(), last_mag_.end(), at(b::kMagData))) {
            std::copy_n(at(b::kMagData), last_mag_.size(), last_mag_.begin());
            s.valid |= kHasMag;
        }
        if (kModeValues[mode_] == b::kModeNdof) {
            for (std::size_t i = 0; i < 4; ++i)
                s.dev_quat[i] = le_i16(at(b::kQuaData) + 2 * i) / b::kQuaLsb;
            // All zero before the fusion has its first estimate: not an attitude.
            if (s.dev_quat != std::array<double, 4>{0, 0, 0, 0}) s.valid |= kHasDevQuat;
        }
        calib_ = *at(b::kCalibStat);
        sys_status_ = *at(b::kSysStatus);
        sys_err_ = *at(b::kSysErr);
        if (sys_status_ == b::kSysSysStatusError) ++sys_errors_;
        out.push_back(s);
        capture_profile_when_calibrated();
        return {1, false};
    }

    std::vector<ControlInfo> controls() const override {
        ControlInfo c;
        c.name = "mode";
        c.type = ControlInfo::Type::menu;
        c.menu = {kModeNames.begin(), kModeNames.end()};
        c.def = std::string(kModeNames[0]);
        c.doc = "amg: raw sensors for imud's estimator; ndof: also the chip's own fused attitude";
        return {c};
    }
    ControlValue get_control(const std::string& name) const override {
        find_control(controls(), name);  // throws for an unknown name
        return std::string(kModeNames[mode_]);
    }
    void set_control(const std::string& name, const ControlValue& value) override {
        const ControlInfo c = find_control(controls(), name);
        mode_ = bno_mode_index(std::get<std::string>(check_control_value(c, value)));
        if (!probed_) return;
        set_mode(b::kModeConfig);
        set_mode(kModeValues[mode_]);
    }

    std::map<std::string, std::uint64_t> stats() const override {
        std::map<std::string, std::uint64_t> s = bus_->stats();  // the UART's retries, ...
        s.insert({{"calib_sys", (calib_ >> 6) & 3u},
                  {"calib_gyr", (calib_ >> 4) & 3u},
                  {"calib_acc", (calib_ >> 2) & 3u},
                  {"calib_mag", calib_ & 3u},
                  {"sys_status", sys_status_},
                  {"sys_err", sys_err_},
                  {"sys_errors", sys_errors_},
                  {"profile_reads", profile_reads_}});
        return s;
    }
    std::vector<std::string> take_warnings() override { return std::exchange(warnings_, {}); }

    std::string saved_state() const override {
        return have_profile_ ? bno055_profile_text(profile_.data()) : std::string();
    }
    void restore_state(const std::string& state) override {
        have_profile_ = bno055_profile_parse(state, profile_.data()) || have_profile_;
    }

private:
    void check_sub_ids(const std::array<std::uint8_t, 4>& id) {
        if (id[1] == b::kAccIdValue && id[2] == b::kMagIdValue && id[3] == b::kGyrIdValue) return;
        warnings_.push_back("bno055: ACC/MAG/GYR_ID read " + format_hex_byte(id[1]) + "/" +
                            format_hex_byte(id[2]) + "/" + format_hex_byte(id[3]) +
                            " (expected 0xfb/0x32/0x0f)");
    }

    // The chip tests itself at power-on (ids of its three sensors, the MCU's memory); a
    // failed part is reported, not refused: its readings may still be usable.
    void check_self_test(std::uint8_t st) {
        if ((st & b::kStAllPassed) == b::kStAllPassed) return;
        static constexpr const char* kParts[4] = {"accelerometer", "magnetometer", "gyroscope",
                                                  "microcontroller"};
        std::string failed;
        for (unsigned i = 0; i < 4; ++i)
            if (!(st & (1u << i))) failed += (failed.empty() ? "" : ", ") + std::string(kParts[i]);
        warnings_.push_back("bno055: power-on self-test failed (ST_RESULT " + format_hex_byte(st) +
                            "): " + failed);
    }

    void set_mode(std::uint8_t mode) {
        bus_->write_u8(b::kOprMode, mode);
        bno_sleep_ms(mode == b::kModeConfig ? b::kToConfigMs : b::kFromConfigMs);
    }

    // Fully calibrated (all four levels 3) after not being so: keep that profile. The chip
    // shows its profile only in CONFIG mode, so this costs one short gap in the data.
    void capture_profile_when_calibrated() {
        const bool full = calib_ == 0xff;
        if (full && !last_full_) {
            set_mode(b::kModeConfig);
            bus_->read(b::kCalibData, profile_);
            set_mode(kModeValues[mode_]);
            have_profile_ = true;
            ++profile_reads_;
        }
        last_full_ = full;
    }

    std::unique_ptr<bus::RegisterBus> bus_;
    std::size_t mode_ = 0;  // index into kModeNames
    bool probed_ = false;
    std::array<std::uint8_t, b::kCalibLen> profile_{};
    bool have_profile_ = false;
    bool last_full_ = false;
    std::array<std::uint8_t, 6> last_mag_{};
    std::uint8_t calib_ = 0, sys_status_ = 0, sys_err_ = 0;
    std::uint64_t sys_errors_ = 0, profile_reads_ = 0;
    std::vector<std::string> warnings_;
};

}  // namespace

std::string bno055_profile_text(const std::uint8_t* profile) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string s = kProfilePrefix;
    for (std::size_t i = 0; i < bno055::kCalibLen; ++i) {
        s += kHex[profile[i] >> 4];
        s += kHex[profile[i] & 0xf];
    }
    return s;
}

bool bno055_profile_parse(const std::string& text, std::uint8_t* profile) {
    const std::string prefix = kProfilePrefix;
    if (text.size() != prefix.size() + 2 * bno055::kCalibLen ||
        text.compare(0, prefix.size(), prefix))
        return false;
    auto nibble = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        return -1;
    };
    std::array<std::uint8_t, bno055::kCalibLen> p{};
    for (std::size_t i = 0; i < p.size(); ++i) {
        const int hi = nibble(text[prefix.size() + 2 * i]);
        const int lo = nibble(text[prefix.size() + 2 * i + 1]);
        if (hi < 0 || lo < 0) return false;
        p[i] = static_cast<std::uint8_t>(hi << 4 | lo);
    }
    std::copy(p.begin(), p.end(), profile);
    return true;
}

std::unique_ptr<ChipDriver> make_bno055(ChipArgs args) {
    return std::make_unique<Bno055>(std::move(args));
}

}  // namespace imud::chips
