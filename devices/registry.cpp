// The table of backends. A new backend adds its folder and one row here.
#include "devices/registry.hpp"

#include "devices/busdev/bno055_uart_device.hpp"
#include "devices/busdev/bus_device.hpp"
#include "devices/common_keys.hpp"
#include "devices/hid/hid_device.hpp"
#include "devices/iio/iio_device.hpp"
#include "devices/replay/replay_device.hpp"
#include "devices/serial/serial_device.hpp"
#include "devices/sim/sim_device.hpp"

namespace imud {
namespace {

// serial: is the streaming protocols' backend, except for the BNO055's register protocol,
// which is polled like a bus chip (devices/busdev/bno055_uart_device).
std::unique_ptr<Device> make_serial_any(const DeviceUri& uri) {
    if (uri.get("protocol", "") == kBno055UartProtocol) return make_bno055_uart_device(uri);
    return make_serial_device(uri);
}

struct Backend {
    const char* scheme;
    const char* summary;  // one line for --help
    std::unique_ptr<Device> (*make)(const DeviceUri&);
    std::string (*summary_of)() = nullptr;  // instead of summary, made from the backend's table
};

// clang-format off  (a table: one row per line)
constexpr Backend kBackends[] = {
    {"sim", "simulated IMU with ground truth: sim:?rate=1000&seed=1&profile=mixed",
     make_sim_device},
    {"replay", "play an IMU log back: replay:/path/log.csv?speed=1|N|max&loop=0|1",
     make_replay_device},
    {"serial", nullptr, make_serial_any, serial_summary},
    {"iio", "Linux IIO IMU: iio:[NAME|iio:deviceN]?buffer=1|0&rate=HZ&trigger=NAME",
     make_iio_device},
    {"hid", "HID IMU via hidraw: hid:VID:PID[:SERIAL]?profile=auto|sensors|NAME&rate=HZ&force=0|1",
     make_hid_device},
    {"i2c", "IMU chip on i2c-dev: i2c:/dev/i2c-1?chip=mpu9250&addr=0x68[&drdy=gpiochip0:17]",
     make_i2c_device},
    {"spi",
     "IMU chip on spidev: spi:/dev/spidev0.0?chip=mpu9250&speed=1000000&mode=0[&drdy=gpiochip0:17]",
     make_spi_device},
};
// clang-format on

}  // namespace

std::vector<std::string> device_schemes() {
    std::vector<std::string> out;
    for (const auto& b : kBackends) out.emplace_back(b.scheme);
    return out;
}

std::vector<DeviceBackendInfo> device_backends() {
    std::vector<DeviceBackendInfo> out;
    for (const auto& b : kBackends)
        out.push_back({b.scheme, b.summary_of ? b.summary_of() : b.summary});
    return out;
}

std::unique_ptr<Device> make_device(const std::string& text) {
    const DeviceUri uri = DeviceUri::parse(text);
    // The keys of every scheme are checked here, then hidden from the backend's own check.
    uri_mount(uri);
    uri_mag_mount(uri);
    for (const auto& b : kBackends)
        if (uri.scheme == b.scheme) return b.make(without_common_keys(uri));
    std::string known;
    for (const auto& s : device_schemes()) known += (known.empty() ? "" : ", ") + s;
    throw uri.error("unknown scheme '" + uri.scheme + "' (known: " + known + ")");
}

}  // namespace imud
