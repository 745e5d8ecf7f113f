// Fuzz target uri: DeviceUri::parse, its documented round trip (parse(str()) gives the same
// fields), the typed accessors, the mount keys of every scheme (a mount that is taken is a
// rotation), and each backend's pure URI -> config step (no device is opened). Only UriError
// may come out.
#include "devices/uri.hpp"

#include <string>

#include "devices/busdev/bus_device.hpp"
#include "devices/common_keys.hpp"
#include "devices/hid/hid_device.hpp"
#include "devices/iio/iio_device.hpp"
#include "devices/replay/replay_device.hpp"
#include "devices/serial/decoder.hpp"
#include "devices/serial/serial_device.hpp"
#include "devices/sim/sim_model.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {

void accessors(const imud::DeviceUri& u) {
    for (const auto& kv : u.query) {
        try {
            (void)u.get_double(kv.first, 0, -1e300, 1e300);
        } catch (const imud::UriError&) {
        }
        try {
            (void)u.get_int(kv.first, 0, -9223372036854775807ll - 1, 9223372036854775807ll);
        } catch (const imud::UriError&) {
        }
        try {
            (void)u.get_bool(kv.first, false);
        } catch (const imud::UriError&) {
        }
    }
    try {
        u.require_known_keys({"rate", "seed"});
    } catch (const imud::UriError&) {
    }
}

void mounts(const imud::DeviceUri& u) {
    for (auto read : {imud::uri_mount, imud::uri_mag_mount}) {
        try {
            if (const auto m = read(u)) FUZZ_CHECK(!imud::rotation_problem(*m));
        } catch (const imud::UriError&) {
        }
    }
}

void backend(const imud::DeviceUri& u) {
    try {
        if (u.scheme == "sim") {
            (void)imud::SimConfig::from_uri(u);
        } else if (u.scheme == "replay") {
            (void)imud::ReplayConfig::from_uri(u);
        } else if (u.scheme == "serial") {
            const auto c = imud::SerialConfig::from_uri(u);
            (void)imud::serial::make_decoder(c.protocol, u);
        } else if (u.scheme == "iio") {
            (void)imud::IioConfig::from_uri(u);
        } else if (u.scheme == "hid") {
            (void)imud::HidConfig::from_uri(u);
        } else if (u.scheme == "i2c" || u.scheme == "spi") {
            (void)imud::BusDeviceConfig::from_uri(u);
        }
    } catch (const imud::UriError&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    imud::DeviceUri u;
    try {
        u = imud::DeviceUri::parse(text);
    } catch (const imud::UriError&) {
        return 0;
    }
    const imud::DeviceUri again = imud::DeviceUri::parse(u.str());  // must not throw
    FUZZ_CHECK(again.scheme == u.scheme);
    FUZZ_CHECK(again.path == u.path);
    FUZZ_CHECK(again.query == u.query);
    FUZZ_CHECK(again.str() == u.str());
    accessors(u);
    mounts(u);
    backend(imud::without_common_keys(u));
    return 0;
}
