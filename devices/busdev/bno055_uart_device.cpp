// The BNO055 in UART mode as a bus device; see bno055_uart_device.hpp.
#include "devices/busdev/bno055_uart_device.hpp"

#include "devices/busdev/bus_device.hpp"
#include "devices/chips/chip_driver.hpp"
#include "devices/reader/reader_loop.hpp"
#include "devices/serial/bno055_uart_bus.hpp"
#include "devices/serial/tty.hpp"

namespace imud {

std::unique_ptr<Device> make_bno055_uart_device(const DeviceUri& uri) {
    if (uri.path.empty())
        throw uri.error("serial needs a device node: serial:/dev/ttyUSB0?protocol=bno055");
    uri.require_known_keys({"protocol", "baud", "rate", "reconnect"}, {{"chip bno055", {"mode"}}});
    // 115200 8N1 is the chip's only rate (datasheet 4.7); baud= is for adapters that differ.
    const long baud = static_cast<long>(uri.get_int("baud", 115200, 1200, 4000000));
    if (!serial::baud_supported(baud))
        throw uri.error("baud: " + std::to_string(baud) + " is not a standard rate");
    std::map<std::string, std::string> options;
    if (uri.has("mode")) {
        options["mode"] = uri.get("mode", "");
        if (options["mode"] != "amg" && options["mode"] != "ndof")
            throw uri.error("mode: expected amg or ndof, got '" + options["mode"] + "'");
    }
    const chips::ChipEntry& chip = chips::find_chip("bno055");
    DeviceInfo info;
    info.uri = uri.text;
    info.driver = "serial";
    info.path = uri.path;
    info.model = "bno055";
    const std::string usb = serial::usb_serial_of(uri.path);
    info.stable_id = usb.empty() ? "serial-" + uri.path + "-bno055" : "usb-" + usb + "-bno055";
    BusDevice::ChipFactory make_chip = [path = uri.path, baud, options, &chip]() {
        chips::ChipArgs args;
        args.bus = std::make_unique<serial::Bno055UartBus>(path, baud);
        args.options = options;
        return chip.make(std::move(args));
    };
    BusLoopOptions opts;
    opts.poll_hz = uri.get_double("rate", 0, 0, 1000);
    opts.reconnect_s = reader::Liveness::from_uri(uri).reconnect_s;
    return std::make_unique<BusDevice>(std::move(info), opts, std::move(make_chip));
}

}  // namespace imud
