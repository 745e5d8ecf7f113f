// Fuzz target config: imud.conf text through parse_config and the devices' mount check. Only
// ConfigError may come out, and a mount that is taken is a rotation.
#include "daemon/config.hpp"

#include <string>

#include "daemon/mount_config.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const imud::Config c = imud::parse_config(text, "imud.conf");
        FUZZ_CHECK(c.save_interval_s >= 0.1 && c.save_interval_s <= 86400);
        for (const auto& d : c.devices)
            for (const auto* m : {&d.mount, &d.mag_mount})
                FUZZ_CHECK(!*m || !imud::rotation_problem(**m));
        imud::check_device_mounts(c);
    } catch (const imud::ConfigError&) {
    }
    return 0;
}
