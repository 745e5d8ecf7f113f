// The URI keys every scheme takes, whatever the backend: mount= and mag_mount= (the sensor's
// rotation into the body frame, devices/mount.hpp). The registry takes them off before the
// backend checks its own keys; the daemon reads them here.
#pragma once

#include <optional>

#include "devices/mount.hpp"
#include "devices/uri.hpp"

namespace imud {

inline constexpr const char* kCommonUriKeys[] = {"mount", "mag_mount"};

/// The same URI without the common keys (text unchanged: messages and DEVICES show it whole).
DeviceUri without_common_keys(const DeviceUri& uri);

/// mount= of `uri` (a preset or r11,...,r33), or nullopt when not given. Throws UriError
/// naming the URI, the key and the matrix when it is not a rotation.
std::optional<Mat3> uri_mount(const DeviceUri& uri);
/// The same for mag_mount=.
std::optional<Mat3> uri_mag_mount(const DeviceUri& uri);

}  // namespace imud
