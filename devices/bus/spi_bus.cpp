#include "devices/bus/spi_bus.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "devices/bus/bus_io.hpp"  // split_transfer, wire_register: the same on both buses
#include "devices/bus/i2c_bus.hpp"
#include "devices/format_number.hpp"

namespace imud::bus {
namespace {}  // namespace

std::vector<std::uint8_t> spi_read_tx(std::uint8_t reg, std::size_t n, const BusQuirks& q) {
    std::vector<std::uint8_t> tx(n + 1, 0);
    tx[0] = wire_register(reg, n, true, q);
    return tx;
}

std::vector<std::uint8_t> spi_write_tx(std::uint8_t reg, std::span<const std::uint8_t> data,
                                       const BusQuirks& q) {
    std::vector<std::uint8_t> tx;
    tx.reserve(data.size() + 1);
    tx.push_back(wire_register(reg, data.size(), false, q));
    tx.insert(tx.end(), data.begin(), data.end());
    return tx;
}

spi_ioc_transfer spi_transfer(const std::uint8_t* tx, std::uint8_t* rx, std::size_t len,
                              const SpiSettings& s) {
    spi_ioc_transfer t{};
    // The uAPI carries user pointers as __u64 on every ABI.
    t.tx_buf = reinterpret_cast<std::uintptr_t>(tx);
    t.rx_buf = reinterpret_cast<std::uintptr_t>(rx);
    t.len = static_cast<std::uint32_t>(len);
    t.speed_hz = s.speed_hz;
    t.bits_per_word = s.bits_per_word;
    t.delay_usecs = 0;
    t.cs_change = 0;
    return t;
}

SpiBus::SpiBus(std::string path, SpiSettings settings, BusQuirks quirks)
    : path_(std::move(path)), settings_(settings), quirks_(quirks) {
    if (settings.mode > 3) throw BusError(path_ + ": SPI mode must be 0..3");
    fd_ = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
        const int err = errno;
        std::string advice;
        if (err == ENOENT) advice = " (no such node; spidev bound to this chip select?)";
        if (err == EACCES || err == EPERM) advice = " (permission denied: imud needs rw access)";
        throw BusError(path_ + ": cannot open" + advice + ": " + std::strerror(err));
    }
    try {
        auto set = [&](unsigned long wr, unsigned long rd, auto want, const char* what) {
            auto v = want;
            if (xioctl(fd_, wr, &v) < 0)
                throw BusError(path_ + ": setting " + what + " to " + std::to_string(want) +
                               " failed: " + std::strerror(errno));
            decltype(want) back{};
            if (xioctl(fd_, rd, &back) < 0)
                throw BusError(path_ + ": reading " + what +
                               " back failed: " + std::strerror(errno));
            return back;
        };
        const std::uint8_t mode = set(SPI_IOC_WR_MODE, SPI_IOC_RD_MODE, settings.mode, "mode");
        if ((mode & 3) != settings.mode)
            throw BusError(path_ + ": mode " + std::to_string(settings.mode) +
                           " requested, the controller reports " + std::to_string(mode & 3));
        const std::uint8_t bits = set(SPI_IOC_WR_BITS_PER_WORD, SPI_IOC_RD_BITS_PER_WORD,
                                      settings.bits_per_word, "bits per word");
        // 0 reads back as "the default", which is 8 bits.
        if (bits != settings.bits_per_word && !(bits == 0 && settings.bits_per_word == 8))
            throw BusError(path_ + ": " + std::to_string(settings.bits_per_word) +
                           " bits per word requested, the controller reports " +
                           std::to_string(bits));
        settings_.mode = static_cast<std::uint8_t>(mode & 3);
        settings_.speed_hz =
            set(SPI_IOC_WR_MAX_SPEED_HZ, SPI_IOC_RD_MAX_SPEED_HZ, settings.speed_hz, "max speed");
    } catch (...) {
        ::close(fd_);
        fd_ = -1;
        throw;
    }
}

SpiBus::~SpiBus() {
    if (fd_ >= 0) ::close(fd_);
}

void SpiBus::transfer(std::vector<std::uint8_t>& tx, std::vector<std::uint8_t>& rx,
                      const char* what, std::uint8_t reg, std::size_t n) {
    rx.assign(tx.size(), 0);
    spi_ioc_transfer t = spi_transfer(tx.data(), rx.data(), tx.size(), settings_);
    const int r = xioctl(fd_, SPI_IOC_MESSAGE(1), &t);
    if (r < 0 || static_cast<std::size_t>(r) != tx.size()) {
        const std::string why =
            r < 0 ? std::strerror(errno)
                  : "moved " + std::to_string(r) + " of " + std::to_string(tx.size()) + " bytes";
        throw BusError(path_ + ": " + what + " of " + std::to_string(n) + " byte" +
                       (n == 1 ? "" : "s") + " at register " + format_hex_byte(reg) +
                       " failed: " + why);
    }
}

void SpiBus::read(std::uint8_t reg, std::span<std::uint8_t> out) {
    if (out.empty()) return;
    std::vector<std::uint8_t> rx;
    for (const auto& c : split_transfer(reg, out.size(), kSpiMaxBurst, path_)) {
        auto tx = spi_read_tx(c.reg, c.len, quirks_);
        transfer(tx, rx, "read", c.reg, c.len);
        std::memcpy(out.data() + c.offset, rx.data() + 1, c.len);
    }
}

void SpiBus::write(std::uint8_t reg, std::span<const std::uint8_t> data) {
    if (data.empty()) return;
    std::vector<std::uint8_t> rx;
    for (const auto& c : split_transfer(reg, data.size(), kSpiMaxBurst, path_)) {
        auto tx = spi_write_tx(c.reg, data.subspan(c.offset, c.len), quirks_);
        transfer(tx, rx, "write", c.reg, c.len);
    }
}

AuxBusOpener spi_aux_opener(std::string path, SpiSettings settings) {
    return [path = std::move(path), settings](std::uint8_t,
                                              BusQuirks quirks) -> std::unique_ptr<RegisterBus> {
        return std::make_unique<SpiBus>(path, settings, quirks);
    };
}

}  // namespace imud::bus
