// MMC5983MA driver: product id, software reset, SET pulse, continuous 50 Hz with auto set/reset.
#include "devices/chips/mag/mmc5983ma.hpp"

#include <array>
#include <chrono>
#include <thread>

#include "devices/format_number.hpp"

namespace imud::chips {
namespace {

namespace mm = mmc5983ma;

class Mmc5983ma final : public MagDriver {
public:
    explicit Mmc5983ma(std::unique_ptr<bus::RegisterBus> b) : bus_(std::move(b)) {
        if (!bus_) throw DeviceError("mmc5983ma: no bus");
    }

    void probe() override {
        const std::uint8_t id = bus_->read_u8(mm::kProductId);
        if (id != mm::kProductIdValue)
            throw DeviceError("mmc5983ma on " + bus_->name() + ": product ID (0x2f) reads " +
                              format_hex_byte(id) + " (expected " +
                              format_hex_byte(mm::kProductIdValue) + ")");
        bus_->write_u8(mm::kControl1, mm::kSwRst);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));  // reset time: 10 ms
        // A SET pulse magnetises the sensor in a known direction before the first reading.
        bus_->write_u8(mm::kControl0, mm::kSet);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        bus_->write_u8(mm::kControl1, 0x00);  // BW = 100 Hz (8 ms measurements)
        bus_->write_u8(mm::kControl0, mm::kAutoSrEn);
        // Continuous at 50 Hz, a set/reset before every measurement (Prd_set = 000).
        bus_->write_u8(mm::kControl2, mm::kEnPrdSet | mm::kCmmEn | mm::kCmFreq50);
    }

    std::string model() const override { return "mmc5983ma"; }
    double odr_hz() const override { return mm::kCmFreqHz[mm::kCmFreq50]; }

    bool read(Vec3d& field_ut) override {
        if (!(bus_->read_u8(mm::kStatus) & mm::kMeasMDone)) return false;
        std::array<std::uint8_t, 7> d{};
        bus_->read(mm::kXout0, d);
        bus_->write_u8(mm::kStatus, mm::kMeasMDone);  // clear the done bit for the next one
        const int shift[3] = {6, 4, 2};
        for (std::size_t i = 0; i < 3; ++i) {
            const std::int32_t raw =
                (d[2 * i] << 10) | (d[2 * i + 1] << 2) | ((d[6] >> shift[i]) & 3);
            field_ut[i] = (raw - mm::kZeroOffset) / mm::kCountsPerGauss * 100.0;
        }
        return true;
    }

private:
    std::unique_ptr<bus::RegisterBus> bus_;
};

}  // namespace

std::unique_ptr<MagDriver> make_mmc5983ma(std::unique_ptr<bus::RegisterBus> bus) {
    return std::make_unique<Mmc5983ma>(std::move(bus));
}

}  // namespace imud::chips
