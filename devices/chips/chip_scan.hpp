// Which chips answer on an I2C bus: each row of chip_table() and mag_table() has an identity
// register at its usual addresses (WHO_AM_I and friends); scan_i2c() reads those registers and
// nothing else (no write: a scan must not disturb a chip another program drives). For
// `imuctl devices --scan --i2c /dev/i2c-N`.
//
// A read-only scan cannot select a register bank: an ICM-20948 or ICM-42688-P left in another
// bank by its last user, or an LSM6DSO family chip left in its embedded-function page, does
// not show its WHO_AM_I and is not listed.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "devices/regbus/register_bus.hpp"

namespace imud::chips {

/// One identity: at each of `addresses` (0 = unused slot), register `reg` reads `value`
/// (`len` bytes; HMC5883L: "H43").
struct ScanSignature {
    const char* row;  ///< chip_table() or mag_table() name
    bool mag;         ///< a mag_table() row (used as `mag=` of another chip)
    std::uint8_t addresses[2];
    std::uint8_t reg;
    std::uint8_t len;
    std::uint8_t value[3];
};

/// Every signature, chips first.
const std::vector<ScanSignature>& scan_signatures();

struct ScanHit {
    std::uint8_t address;
    std::string row;
    bool mag;
};

/// Opens one 7-bit address of the bus; throws (BusError) or returns nullptr when it cannot.
using ScanOpener = std::function<std::unique_ptr<bus::RegisterBus>(std::uint8_t address)>;

/// Every (address, row) whose identity register matches, in address order. An address that
/// does not answer (NACK: the read throws BusError) is skipped.
std::vector<ScanHit> scan_i2c(const ScanOpener& open);

}  // namespace imud::chips
