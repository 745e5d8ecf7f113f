// A device's mount in imud.conf (`mount = [[r11,r12,r13],[..],[..]]` or a preset / nine
// numbers as a string) and in its URI (mount=, mag_mount=): read, checked, and combined.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "daemon/config.hpp"
#include "devices/mount.hpp"

namespace imud {

/// A mount value at node `n`: an array of three rows of three numbers, or a string (a preset
/// or "r11,...,r33"), checked to be a rotation. Throws ConfigError "FILE:LINE:COL: key ...".
Mat3 parse_mount_value(const std::string& source, const toml::node& n, const std::string& key);

/// The mount of a device: the config's keys, else the URI's (given in both places is an
/// error, whichever should win would surprise someone). Throws UriError (a bad URI mount) or
/// MountError.
Mount device_mount(const DeviceConfig& cfg);

/// Every device's mount, checked before anything opens: throws ConfigError naming the device
/// and the matrix, so imud refuses to start (or a reload is refused) on a non-rotation. A URI
/// that does not parse at all is left to the device's own open (logged, the others run).
void check_device_mounts(const Config& cfg);

}  // namespace imud
