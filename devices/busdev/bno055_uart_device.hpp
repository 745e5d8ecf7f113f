// `serial:/dev/ttyUSB0?protocol=bno055[&baud=115200][&mode=amg|ndof][&rate=HZ][&reconnect=S]`:
// the BNO055 chip core (devices/chips/bosch/bno055) on its UART register bus
// (devices/serial/bno055_uart_bus), polled by the bus device like an I2C chip without drdy.
// The registry sends `serial:` URIs with protocol=bno055 here; the streaming protocols go to
// devices/serial/serial_device.
#pragma once

#include <memory>

#include "devices/device.hpp"
#include "devices/uri.hpp"

namespace imud {

inline constexpr const char* kBno055UartProtocol = "bno055";

/// Throws UriError for a bad key or value; the tty is opened by start().
std::unique_ptr<Device> make_bno055_uart_device(const DeviceUri& uri);

}  // namespace imud
