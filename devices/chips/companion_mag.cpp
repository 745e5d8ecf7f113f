// CompanionMag: a mag_table() magnetometer beside a chip on the same I2C bus.
#include "devices/chips/companion_mag.hpp"

#include <algorithm>
#include <cmath>

namespace imud::chips {

CompanionMag::CompanionMag(std::string chip, const std::string& name) : chip_(std::move(chip)) {
    if (!name.empty() && name != "none") entry_ = &find_mag(name);
}

void CompanionMag::open(const bus::AuxBusOpener& open_aux, bool spi, const std::string& bus_name) {
    mag_.reset();
    if (!entry_) return;
    if (spi || !open_aux)
        throw DeviceError(chip_ + " on " + bus_name + ": mag=" + entry_->name +
                          " is an I2C magnetometer on the same bus; this bus opens no I2C "
                          "address (SPI?)");
    auto m = entry_->make(open_aux(entry_->i2c_address, entry_->quirks));
    m->probe();
    mag_ = std::move(m);
}

void CompanionMag::set_host_odr(double hz) {
    if (!mag_) return;
    // At least as often as the magnetometer measures: an empty poll is cheap, a lost reading
    // is not.
    every_ = static_cast<std::size_t>(std::max(1.0, std::floor(hz / mag_->odr_hz() + 1e-9)));
    since_ = 0;
}

void CompanionMag::poll(std::vector<Sample>& out, std::size_t first_new) {
    if (!mag_ || out.size() <= first_new) return;
    since_ += out.size() - first_new;
    if (since_ < every_) return;
    since_ = 0;
    Vec3d f{};
    try {
        if (!mag_->read(f)) return;
    } catch (const bus::BusError&) {
        ++errors_;  // a magnetometer that stops answering must not stop the IMU
        return;
    }
    out.back().mag = f;
    out.back().valid |= kHasMag;
    ++readings_;
}

void CompanionMag::add_stats(std::map<std::string, std::uint64_t>& s) const {
    if (!entry_) return;
    s["mag_readings"] = readings_;
    s["mag_errors"] = errors_;
    if (mag_)
        for (const auto& [k, v] : mag_->stats()) s["mag_" + k] = v;
}

}  // namespace imud::chips
