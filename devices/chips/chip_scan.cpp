// The identity table and the read-only I2C scan; see chip_scan.hpp.
#include "devices/chips/chip_scan.hpp"

#include <algorithm>
#include <array>
#include <map>

namespace imud::chips {

const std::vector<ScanSignature>& scan_signatures() {
    // clang-format off  (a table: one row per line)
    static const std::vector<ScanSignature> table = {
        // {row, mag, {addresses}, reg, len, {value}}
        {"mpu6050", false, {0x68, 0x69}, 0x75, 1, {0x68}},
        {"mpu6500", false, {0x68, 0x69}, 0x75, 1, {0x70}},
        {"mpu9250", false, {0x68, 0x69}, 0x75, 1, {0x71}},
        {"mpu9250", false, {0x68, 0x69}, 0x75, 1, {0x73}},  // MPU-9255
        {"icm20948", false, {0x68, 0x69}, 0x00, 1, {0xea}},
        {"icm42688", false, {0x68, 0x69}, 0x75, 1, {0x47}},
        {"icm42605", false, {0x68, 0x69}, 0x75, 1, {0x42}},
        {"lsm9ds1", false, {0x6a, 0x6b}, 0x0f, 1, {0x68}},
        {"lsm6dsox", false, {0x6a, 0x6b}, 0x0f, 1, {0x6c}},  // or lsm6dso: the same WHO_AM_I
        {"ism330dhcx", false, {0x6a, 0x6b}, 0x0f, 1, {0x6b}},
        {"bno055", false, {0x28, 0x29}, 0x00, 1, {0xa0}},  // CHIP_ID, page 0 only
        {"ak8963", true, {0x0c, 0}, 0x00, 1, {0x48}},
        {"qmc5883l", true, {0x0d, 0}, 0x0d, 1, {0xff}},
        {"hmc5883l", true, {0x1e, 0}, 0x0a, 3, {'H', '4', '3'}},
        {"lis3mdl", true, {0x1e, 0}, 0x0f, 1, {0x3d}},
        {"lis3mdl_1c", true, {0x1c, 0}, 0x0f, 1, {0x3d}},
        {"lis2mdl", true, {0x1e, 0}, 0x4f, 1, {0x40}},
        {"mmc5983ma", true, {0x30, 0}, 0x2f, 1, {0x30}},
    };
    // clang-format on
    return table;
}

std::vector<ScanHit> scan_i2c(const ScanOpener& open) {
    // Every address once, each of its registers read once.
    std::map<std::uint8_t, std::vector<const ScanSignature*>> by_address;
    for (const auto& s : scan_signatures())
        for (std::uint8_t a : s.addresses)
            if (a != 0) by_address[a].push_back(&s);
    std::vector<ScanHit> hits;
    for (const auto& [address, sigs] : by_address) {
        std::unique_ptr<bus::RegisterBus> b;
        try {
            b = open(address);
        } catch (const DeviceError&) {
            continue;
        }
        if (!b) continue;
        std::map<std::uint8_t, std::array<std::uint8_t, 3>> seen;
        for (const ScanSignature* s : sigs) {
            auto it = seen.find(s->reg);
            if (it == seen.end()) {
                std::array<std::uint8_t, 3> v{};
                try {
                    b->read(s->reg, {v.data(), s->len});  // no more than the identity
                } catch (const DeviceError&) {
                    break;  // nothing answers here
                }
                it = seen.emplace(s->reg, v).first;
            }
            if (std::equal(s->value, s->value + s->len, it->second.begin()))
                hits.push_back({address, s->row, s->mag});
        }
    }
    return hits;
}

}  // namespace imud::chips
