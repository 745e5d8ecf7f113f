// Where a hidraw node sits in sysfs: its report descriptor (hidapi 0.13 has no call for it),
// the USB device above it (VID:PID, serial) and whether the kernel's hid-sensor-hub already
// serves it as IIO devices. Every function takes the sysfs root, so tests use a generated tree.
//   <root>/class/hidraw/hidrawN/device            → the HID device (0003:VVVV:PPPP.NNNN)
//   <root>/class/hidraw/hidrawN/device/report_descriptor
//   <HID device>/HID-SENSOR-200073.N.auto/iio:deviceM   (hid-sensor-hub + hid-sensor-accel-3d)
//   <HID device>/../..  (the USB device: idVendor, idProduct, serial, product)
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace imud::hid {

/// The first line of a sysfs attribute, without its newline and trailing spaces; "" when the
/// file is missing or unreadable.
std::string read_sysfs_line(const std::filesystem::path& p);

/// "hidraw3" for "/dev/hidraw3" (a symlink to the node is followed); "" when `dev_path` does
/// not name a hidraw node.
std::string hidraw_name(const std::string& dev_path);

/// The HID device directory of hidraw node `name` (resolved), nullopt when absent.
std::optional<std::filesystem::path> hid_sysfs_dir(const std::string& sysfs_root,
                                                   const std::string& name);

/// The report descriptor of hidraw node `name`, at most 4096 bytes (HID_MAX_DESCRIPTOR_SIZE).
/// Throws DeviceError naming the file when it is missing, unreadable or longer.
std::vector<std::uint8_t> read_report_descriptor(const std::string& sysfs_root,
                                                 const std::string& name);

struct UsbIdentity {
    std::uint16_t vid = 0, pid = 0;
    std::string serial;      ///< "" when the device has none
    std::string product;     ///< "" when the device has none
    std::string sysfs_name;  ///< "1-1.2"
};
/// The USB device above `dir` (the first ancestor with idVendor), nullopt for non-USB HID.
std::optional<UsbIdentity> usb_identity_of(const std::filesystem::path& dir);

/// The IIO devices hid-sensor-hub made from HID device `hid_dir`: "iio:device0 (accel_3d)"...
/// Empty when the kernel does not serve it (no HID-SENSOR-* child with an iio:device).
std::vector<std::string> iio_devices_of_hid(const std::filesystem::path& hid_dir);

}  // namespace imud::hid
