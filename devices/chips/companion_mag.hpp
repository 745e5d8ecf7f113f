// A `mag=` magnetometer on the same I2C bus as a chip that has no bypass switch of its own
// (ICM-42688-P, LSM6DSO/ISM330DHCX boards carrying a LIS3MDL, LIS2MDL or MMC5983MA): opened
// through the aux opener at its mag_table() address, probed with the chip, and polled every
// ⌊ODR / mag ODR⌋ samples. Its field is passed on in the magnetometer's own axes (the board
// decides how it sits). A transfer that fails is counted ("mag_errors") and the IMU sample goes
// out without a field.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "devices/chips/chip_driver.hpp"

namespace imud::chips {

class CompanionMag {
public:
    /// `name` is "none" (or empty) or a mag_table() row; an unknown name throws DeviceError
    /// listing the rows. Touches no bus.
    CompanionMag(std::string chip, const std::string& name);

    bool wanted() const { return entry_ != nullptr; }
    bool present() const { return static_cast<bool>(mag_); }
    /// Opens and probes the magnetometer (when one is wanted). Throws DeviceError when the bus
    /// opens no aux address (SPI) or the magnetometer does not answer as itself.
    void open(const bus::AuxBusOpener& open_aux, bool spi, const std::string& bus_name);
    /// The host chip's output rate changed: recompute how often to poll.
    void set_host_odr(double hz);
    /// Counts the samples out[first_new..] and, when a poll is due, reads the magnetometer and
    /// puts a new field on the newest sample.
    void poll(std::vector<Sample>& out, std::size_t first_new);
    /// "mag_readings", "mag_errors" and the magnetometer's own counters ("mag_" prefixed).
    void add_stats(std::map<std::string, std::uint64_t>& s) const;

private:
    std::string chip_;
    const MagEntry* entry_ = nullptr;
    std::unique_ptr<MagDriver> mag_;
    std::size_t every_ = 1;
    std::size_t since_ = 0;
    std::uint64_t readings_ = 0;
    std::uint64_t errors_ = 0;
};

}  // namespace imud::chips
