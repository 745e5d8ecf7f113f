// LIS3MDL driver: identity, soft reset, continuous 80 Hz ultra-high performance, ZYXDA-gated reads.
#include "devices/chips/mag/lis3mdl.hpp"

#include <chrono>
#include <thread>

#include "devices/byte_order.hpp"
#include "devices/format_number.hpp"

namespace imud::chips {
namespace {

namespace l3 = lis3mdl;

constexpr std::uint8_t kL3Ctrl1 = 0x7c;  // OM = 11 (X/Y ultra-high performance), DO = 80 Hz
constexpr std::uint8_t kL3Ctrl4 = 0x0c;  // OMZ = 11
constexpr unsigned kL3Fs = 0;            // ±4 gauss: the finest, the Earth's field is < 0.7

class Lis3mdl final : public MagDriver {
public:
    explicit Lis3mdl(std::unique_ptr<bus::RegisterBus> b) : bus_(std::move(b)) {
        if (!bus_) throw DeviceError("lis3mdl: no bus");
    }

    void probe() override {
        const std::uint8_t who = bus_->read_u8(l3::kWhoAmI);
        if (who != l3::kWhoAmIValue)
            throw DeviceError("lis3mdl on " + bus_->name() + ": WHO_AM_I reads " +
                              format_hex_byte(who) + " (expected " +
                              format_hex_byte(l3::kWhoAmIValue) + ")");
        // SOFT_RST puts the configuration and user registers back to their defaults; the bit
        // clears itself.
        bus_->write_u8(l3::kCtrlReg2, l3::kSoftRst);
        for (int i = 0; bus_->read_u8(l3::kCtrlReg2) & l3::kSoftRst; ++i) {
            if (i == 20)
                throw DeviceError("lis3mdl on " + bus_->name() + ": SOFT_RST did not clear");
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        bus_->write_u8(l3::kCtrlReg1, kL3Ctrl1);
        bus_->write_u8(l3::kCtrlReg2, static_cast<std::uint8_t>(kL3Fs << 5));
        bus_->write_u8(l3::kCtrlReg4, kL3Ctrl4);
        bus_->write_u8(l3::kCtrlReg5, l3::kBdu);
        bus_->write_u8(l3::kCtrlReg3, 0x00);  // MD = 00: continuous conversion
    }

    std::string model() const override { return "lis3mdl"; }
    double odr_hz() const override { return l3::kOdrHz[7]; }

    bool read(Vec3d& field_ut) override {
        const std::uint8_t st = bus_->read_u8(l3::kStatusReg);
        if (st & l3::kStatusZyxor) ++overruns_;
        if (!(st & l3::kStatusZyxda)) return false;
        std::array<std::uint8_t, 6> d{};
        bus_->read(l3::kOutXL, d);  // the row's burst quirk adds the auto-increment bit
        const double k = 100.0 / l3::kLsbPerGauss[kL3Fs];  // µT per LSB
        for (std::size_t i = 0; i < 3; ++i) field_ut[i] = le_i16(&d[2 * i]) * k;
        return true;
    }

    std::map<std::string, std::uint64_t> stats() const override {
        return {{"overruns", overruns_}};
    }

private:
    std::unique_ptr<bus::RegisterBus> bus_;
    std::uint64_t overruns_ = 0;
};

}  // namespace

std::unique_ptr<MagDriver> make_lis3mdl(std::unique_ptr<bus::RegisterBus> bus) {
    return std::make_unique<Lis3mdl>(std::move(bus));
}

}  // namespace imud::chips
