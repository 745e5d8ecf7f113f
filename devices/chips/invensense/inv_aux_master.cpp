#include "devices/chips/invensense/inv_aux_master.hpp"

#include <cstdio>
#include <thread>

#include "devices/format_number.hpp"

namespace imud::chips::inv {

InvTiming default_timing() {
    InvTiming t;
    t.sleep = [](std::chrono::microseconds d) { std::this_thread::sleep_for(d); };
    return t;
}

AuxMasterBus::AuxMasterBus(AuxMasterPort& port, std::uint8_t address, InvTiming timing)
    : port_(port), address_(static_cast<std::uint8_t>(address & 0x7f)), timing_(std::move(timing)) {
    if (!timing_.sleep) timing_.sleep = default_timing().sleep;
}

std::string AuxMasterBus::name() const {
    return port_.port_name() + " aux " + format_hex_byte(address_) + " (I2C master)";
}

void AuxMasterBus::read(std::uint8_t reg, std::span<std::uint8_t> out) {
    for (auto& b : out) {
        b = transact(true, reg, 0);
        reg = static_cast<std::uint8_t>(reg + 1);
    }
}

void AuxMasterBus::write(std::uint8_t reg, std::span<const std::uint8_t> data) {
    for (auto b : data) {
        transact(false, reg, b);
        reg = static_cast<std::uint8_t>(reg + 1);
    }
}

std::uint8_t AuxMasterBus::transact(bool read, std::uint8_t reg, std::uint8_t data_out) {
    port_.slv4_start(static_cast<std::uint8_t>(address_ | (read ? 0x80 : 0x00)), reg, data_out);
    // The master runs the transaction in its next cycle (one sample period); poll for it, bounded.
    for (int i = 0; i <= timing_.aux_polls; ++i) {
        const std::uint8_t st = port_.mst_status();
        if (st & kMstStatusSlv4Nack)
            throw bus::BusError(name() + ": NACK at register " + format_hex_byte(reg));
        if (st & kMstStatusSlv4Done) return read ? port_.slv4_data_in() : 0;
        timing_.sleep(timing_.aux_poll);
    }
    throw bus::BusError(name() + ": no SLV4_DONE for register " + format_hex_byte(reg) +
                        " (I2C master off?)");
}

}  // namespace imud::chips::inv
