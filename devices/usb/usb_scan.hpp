// USB candidates for imud: libusb lists the devices, a VID:PID table (the known vendor profiles
// plus the ones the user configures) and the HID Sensors check pick the IMUs, and sysfs maps
// each to the nodes the backends open (hidraw or tty). `imuctl devices --scan` prints this.
// Strings (serial, product) come from sysfs, which any user may read, not from a device open.
//   /sys/bus/usb/devices/<bus>-<port>[.<port>...]/            idVendor, idProduct, serial
//     <bus>-<ports>:<config>.<interface>/tty/ttyACM0          (cdc-acm)
//     <bus>-<ports>:<config>.<interface>/ttyUSB0/tty/ttyUSB0  (usb-serial: ftdi_sio, cp210x)
//     <bus>-<ports>:<config>.<interface>/0003:VVVV:PPPP.NNNN/hidraw/hidraw0
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imud::usb {

struct UsbId {
    std::uint16_t vid = 0, pid = 0;
    bool operator==(const UsbId&) const = default;
};

struct KnownUsbDevice {
    UsbId id;
    std::string what;    ///< "dualsense (hid vendor profile)"
    std::string scheme;  ///< the backend that reads it: "hid"
};

/// The built-in table: every HID vendor profile.
std::vector<KnownUsbDevice> known_usb_devices();

/// "1234:abcd" or a comma/space separated list of them. Throws std::invalid_argument naming
/// the bad entry.
std::vector<UsbId> parse_usb_ids(const std::string& text);
std::string usb_id_string(UsbId id);  ///< "054c:0ce6"

/// Why VID:PID is a candidate ("configured", or the known entry's `what`), nullopt when it
/// is not. Configured entries win over known ones. Pure.
std::optional<std::string> match_usb(UsbId id, std::span<const UsbId> configured,
                                     std::span<const KnownUsbDevice> known);

/// sysfs name of a USB device from libusb's bus number and port chain: "1-1.4".
std::string usb_sysfs_name(std::uint8_t bus, std::span<const std::uint8_t> ports);

struct UsbNode {
    std::string kind;          ///< "hidraw", "tty", or "iio" (a HID Sensors hub with no hidraw)
    std::string path;          ///< "/dev/hidraw0", "/dev/ttyACM0"
    bool hid_sensors = false;  ///< hidraw whose report descriptor has an accel or gyro
    std::string iio;           ///< hidraw served by hid-sensor-hub: "iio:device0 (accel_3d), ..."
    std::string iio_parent;    ///< then: the HID device's sysfs name, for an iio: URI
};

/// The nodes of USB device `sysfs_name` under `sysfs_root`, sorted by path.
std::vector<UsbNode> usb_nodes(const std::string& sysfs_root, const std::string& sysfs_name);

struct UsbCandidate {
    UsbId id;
    std::string sysfs_name;  ///< "1-1.4"
    std::string serial, manufacturer, product;
    std::string reason;  ///< why it is listed
    std::vector<UsbNode> nodes;
    std::string uri;  ///< a URI that opens it ("" when no node maps)
};

/// The URI to suggest for a candidate: the iio: backend when IIO serves its HID Sensors hub
/// (one device, one path), else hid:VID:PID[:serial] for hidraw, else serial:<tty>. Pure.
std::string suggest_uri(const UsbCandidate& c);

/// USB device `sysfs_name` as a candidate, nullopt when it is neither known, configured nor a
/// HID Sensors hub. Reads its nodes and strings from sysfs under `sysfs_root`.
std::optional<UsbCandidate> usb_candidate(UsbId id, const std::string& sysfs_name,
                                          std::span<const UsbId> configured,
                                          const std::string& sysfs_root = "/sys");

/// Every USB device that is known, configured, or has a HID Sensors hidraw node. Throws
/// std::runtime_error when libusb cannot be initialised.
std::vector<UsbCandidate> scan_usb(std::span<const UsbId> configured,
                                   const std::string& sysfs_root = "/sys");

/// The same from sysfs alone (<root>/bus/usb/devices): for tests and where libusb is absent.
std::vector<UsbCandidate> scan_usb_sysfs(std::span<const UsbId> configured,
                                         const std::string& sysfs_root = "/sys");

}  // namespace imud::usb
