// LIS2MDL driver: identity, soft reset, continuous 100 Hz with offset cancellation.
#include "devices/chips/mag/lis2mdl.hpp"

#include <array>
#include <chrono>
#include <thread>

#include "devices/byte_order.hpp"
#include "devices/format_number.hpp"

namespace imud::chips {
namespace {

namespace l2 = lis2mdl;

class Lis2mdl final : public MagDriver {
public:
    explicit Lis2mdl(std::unique_ptr<bus::RegisterBus> b) : bus_(std::move(b)) {
        if (!bus_) throw DeviceError("lis2mdl: no bus");
    }

    void probe() override {
        const std::uint8_t who = bus_->read_u8(l2::kWhoAmI);
        if (who != l2::kWhoAmIValue)
            throw DeviceError("lis2mdl on " + bus_->name() + ": WHO_AM_I reads " +
                              format_hex_byte(who) + " (expected " +
                              format_hex_byte(l2::kWhoAmIValue) + ")");
        bus_->write_u8(l2::kCfgA, l2::kSoftRst);  // registers to defaults; the bit self-clears
        for (int i = 0; bus_->read_u8(l2::kCfgA) & l2::kSoftRst; ++i) {
            if (i == 20)
                throw DeviceError("lis2mdl on " + bus_->name() + ": SOFT_RST did not clear");
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        bus_->write_u8(l2::kCfgC, l2::kBdu);
        bus_->write_u8(l2::kCfgB, l2::kOffCanc);
        bus_->write_u8(l2::kCfgA, l2::kCompTempEn | l2::kOdr100);  // MD = 00: continuous
    }

    std::string model() const override { return "lis2mdl"; }
    double odr_hz() const override { return l2::kOdrHz[3]; }

    bool read(Vec3d& field_ut) override {
        const std::uint8_t st = bus_->read_u8(l2::kStatusReg);
        if (st & l2::kStatusZyxor) ++overruns_;
        if (!(st & l2::kStatusZyxda)) return false;
        std::array<std::uint8_t, 6> d{};
        bus_->read(l2::kOutXL, d);
        const double k = l2::kMgaussPerLsb * 0.1;  // µT per LSB (1 mgauss = 0.1 µT)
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

std::unique_ptr<MagDriver> make_lis2mdl(std::unique_ptr<bus::RegisterBus> bus) {
    return std::make_unique<Lis2mdl>(std::move(bus));
}

}  // namespace imud::chips
