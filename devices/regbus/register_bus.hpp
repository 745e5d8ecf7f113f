// The register bus every chip driver talks to, in the spirit of the kernel's regmap: the chip core
// reads and writes 8-bit registers and never learns whether they sit behind I2C or SPI. Bus
// quirks (the SPI read flag, the auto-increment flag some chips want for bursts) live in
// BusQuirks, set by the bus glue from the chip's table, not in the chip code.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>

#include "devices/device.hpp"

namespace imud::bus {

/// A transfer failed or the bus cannot do what was asked. what() names the bus and address
/// ("i2c-1@0x68: read of register 0x3b failed: Remote I/O error").
class BusError : public DeviceError {
public:
    using DeviceError::DeviceError;
};

/// Register-address bits a chip wants on the wire (regmap's read_flag_mask and friends).
struct BusQuirks {
    std::uint8_t read_flag = 0;   ///< OR'ed into the register address of every read (SPI: 0x80)
    std::uint8_t burst_flag = 0;  ///< OR'ed into the address of multi-byte transfers (LSM9DS1 mag)
};

class RegisterBus {
public:
    virtual ~RegisterBus() = default;
    RegisterBus(const RegisterBus&) = delete;
    RegisterBus& operator=(const RegisterBus&) = delete;

    /// "i2c-1@0x68", "spidev0.0": what error messages and logs call this bus.
    virtual std::string name() const = 0;
    /// Reads out.size() consecutive registers starting at `reg` (one combined transfer where the
    /// bus can; split into ≤32-byte SMBus block reads where it cannot). Throws BusError.
    virtual void read(std::uint8_t reg, std::span<std::uint8_t> out) = 0;
    /// Writes `data` to consecutive registers starting at `reg`. Throws BusError.
    virtual void write(std::uint8_t reg, std::span<const std::uint8_t> data) = 0;
    /// Largest burst one read() call turns into a single transfer (SMBus: 32).
    virtual std::size_t max_burst() const = 0;
    /// The bus's own counters, for the chip core to pass on in its stats() (the BNO055's UART
    /// protocol: retries, garbage bytes); most buses have none.
    virtual std::map<std::string, std::uint64_t> stats() const { return {}; }

    std::uint8_t read_u8(std::uint8_t reg) {
        std::uint8_t v = 0;
        read(reg, {&v, 1});
        return v;
    }
    void write_u8(std::uint8_t reg, std::uint8_t value) { write(reg, {&value, 1}); }

protected:
    RegisterBus() = default;
};

/// Opens a second device for the same chip core: on I2C another 7-bit address on the same adapter
/// (AK8963 at 0x0c behind the MPU-9250's bypass, the LSM9DS1 magnetometer at 0x1e); on SPI the
/// node given by the URI's `aux=` key (the LSM9DS1 magnetometer's own chip select), where the
/// address is ignored. Throws DeviceError when there is no such device (SPI without `aux=`): a
/// core that has its own I2C master (MPU-9250 on SPI) uses that instead of calling this.
using AuxBusOpener =
    std::function<std::unique_ptr<RegisterBus>(std::uint8_t address, BusQuirks quirks)>;

}  // namespace imud::bus
