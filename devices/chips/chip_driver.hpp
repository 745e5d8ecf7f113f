// A chip driver: the chip core of one IMU (or IMU + magnetometer pair) behind a RegisterBus.
// Like the kernel's inv_mpu_core it knows registers, scaling and the FIFO, and nothing of the bus,
// the thread or the clock: the backend that owns it (devices/busdev/bus_device.cpp) decides when to
// read and stamps the time. Every call may throw bus::BusError or DeviceError.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "devices/control.hpp"
#include "devices/regbus/register_bus.hpp"
#include "devices/sample.hpp"
#include "devices/self_test.hpp"

namespace imud::chips {

/// What a read found besides the samples.
struct ChipReadResult {
    std::size_t samples = 0;     ///< samples appended to `out`, oldest first
    bool fifo_overflow = false;  ///< the chip dropped samples since the last read
};

class ChipDriver {
public:
    virtual ~ChipDriver() = default;
    ChipDriver(const ChipDriver&) = delete;
    ChipDriver& operator=(const ChipDriver&) = delete;

    /// Checks WHO_AM_I (a wrong chip throws DeviceError naming what was found and expected),
    /// resets, and configures the defaults or the given controls. Called once before read().
    virtual void probe() = 0;
    /// "mpu9250", "icm20948", ... after probe(): the chip actually found.
    virtual std::string model() const = 0;
    virtual bool has_mag() const = 0;
    /// The output data rate now configured [Hz].
    virtual double odr_hz() const = 0;

    /// Reads what the chip holds now (the FIFO in bursts, or the data registers once), scaled
    /// to SI; t_ns is left 0 for the backend to stamp. Magnetometer readings are attached to the
    /// sample they arrived with (kHasMag), temperature likewise (kHasTemp).
    virtual ChipReadResult read(std::vector<Sample>& out) = 0;

    virtual std::vector<ControlInfo> controls() const = 0;
    virtual ControlValue get_control(const std::string& name) const = 0;
    /// Applies a control (output data rate, full-scale ranges, DLPF) to the chip.
    virtual void set_control(const std::string& name, const ControlValue& value) = 0;
    /// Chip counters for ?DEVICES ("fifo_overflows", "mag_errors", ...).
    virtual std::map<std::string, std::uint64_t> stats() const { return {}; }
    /// What the user should hear since the last call (after probe(): "WHO_AM_I 0x70 is mpu6500;
    /// running as mpu6500"). A chip core has no log: the backend puts these in its status.
    virtual std::vector<std::string> take_warnings() { return {}; }
    /// Opaque chip state the daemon saves with the device's state (BNO055: its calibration
    /// profile); "" = nothing to save.
    virtual std::string saved_state() const { return {}; }
    /// What an earlier run's saved_state() returned, given before probe() (which applies it).
    /// Text the chip does not recognise is ignored.
    virtual void restore_state(const std::string& /*state*/) {}

    /// Runs the chip's own self-test after probe() (it takes a second or so), then configures
    /// the chip as before and empties its FIFO, so read() goes on. Throws DeviceError when the
    /// chip has none (the default), bus::BusError when the bus fails meanwhile.
    virtual SelfTestResult self_test();

protected:
    ChipDriver() = default;
};

/// How a chip driver is made: the main bus, the opener for aux addresses (empty on SPI), and the
/// URI query (chip-specific keys such as `mag=qmc5883l` or `fifo=0`), already checked for
/// unknown keys by the backend.
struct ChipArgs {
    std::unique_ptr<bus::RegisterBus> bus;
    bus::AuxBusOpener open_aux;
    std::map<std::string, std::string> options;
    bool spi = false;  ///< the core disables the chip's I2C interface on SPI where it has one
};

struct ChipEntry {
    const char* name;           ///< URI value of `chip=`
    const char* summary;        ///< one line for --help and the man page
    bus::BusQuirks i2c_quirks;  ///< what the I2C glue must set for this chip
    bus::BusQuirks spi_quirks;  ///< what the SPI glue must set for this chip
    std::uint8_t default_i2c_address;
    const char* const* option_keys;  ///< nullptr-terminated list of the chip's own URI keys
    std::unique_ptr<ChipDriver> (*make)(ChipArgs args);
};

/// A magnetometer a chip core reads through an aux bus (GY-87: MPU-6050 + QMC5883L or
/// HMC5883L behind its I2C bypass). Same rules as ChipDriver: registers and scaling only.
class MagDriver {
public:
    virtual ~MagDriver() = default;
    MagDriver(const MagDriver&) = delete;
    MagDriver& operator=(const MagDriver&) = delete;

    /// Checks the chip's identity registers, resets and starts continuous measurement.
    virtual void probe() = 0;
    virtual std::string model() const = 0;
    virtual double odr_hz() const = 0;
    /// True and the field in µT (sensor frame of the magnetometer chip) when a new reading was
    /// ready; false when none was (not an error). Overflowed readings are dropped and counted.
    virtual bool read(Vec3d& field_ut) = 0;
    virtual std::map<std::string, std::uint64_t> stats() const { return {}; }

protected:
    MagDriver() = default;
};

struct MagEntry {
    const char* name;  ///< URI value of `mag=`
    std::uint8_t i2c_address;
    bus::BusQuirks quirks;
    std::unique_ptr<MagDriver> (*make)(std::unique_ptr<bus::RegisterBus> bus);
};

/// The magnetometer table (devices/chips/chip_table.cpp); names are unique.
const std::vector<MagEntry>& mag_table();
/// The entry called `name`; throws DeviceError listing the known magnetometers.
const MagEntry& find_mag(const std::string& name);

/// The chip table (devices/chips/chip_table.cpp); names are unique.
const std::vector<ChipEntry>& chip_table();
/// The entry called `name`; throws DeviceError listing the known chips.
const ChipEntry& find_chip(const std::string& name);

}  // namespace imud::chips
