#include "devices/common_keys.hpp"

namespace imud {
namespace {

std::optional<Mat3> mount_key(const DeviceUri& uri, const char* key) {
    if (!uri.has(key)) return std::nullopt;
    try {
        return parse_mount(uri.get(key, ""));
    } catch (const MountError& e) {
        throw uri.error(std::string(key) + ": " + e.what());
    }
}

}  // namespace

DeviceUri without_common_keys(const DeviceUri& uri) {
    DeviceUri out = uri;
    for (const char* key : kCommonUriKeys) out.query.erase(key);
    return out;
}

std::optional<Mat3> uri_mount(const DeviceUri& uri) { return mount_key(uri, "mount"); }

std::optional<Mat3> uri_mag_mount(const DeviceUri& uri) { return mount_key(uri, "mag_mount"); }

}  // namespace imud
