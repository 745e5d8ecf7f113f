// The chip and magnetometer tables. A new chip adds its folder under devices/chips/ and one row
// here; the bus backend (devices/busdev/bus_device.cpp) looks chips up by the URI's `chip=`.
#include "devices/chips/bosch/bno055.hpp"
#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/ak09916.hpp"
#include "devices/chips/invensense/ak8963.hpp"
#include "devices/chips/invensense/icm20948.hpp"
#include "devices/chips/invensense/icm42688.hpp"
#include "devices/chips/invensense/inv_mpu_chips.hpp"
#include "devices/chips/mag/hmc5883l.hpp"
#include "devices/chips/mag/lis2mdl.hpp"
#include "devices/chips/mag/lis3mdl.hpp"
#include "devices/chips/mag/mmc5983ma.hpp"
#include "devices/chips/mag/qmc5883l.hpp"
#include "devices/chips/st/lsm6dsx.hpp"
#include "devices/chips/st/lsm9ds1.hpp"
#include "devices/text.hpp"

namespace imud::chips {

const std::vector<ChipEntry>& chip_table() {
    // clang-format off  (a table: one row per line)
    static const std::vector<ChipEntry> table = {
        // rows: {name, summary, i2c_quirks, spi_quirks, default_i2c_address, option_keys, make}
        {"mpu6050",
         "InvenSense MPU-6050 accel/gyro (GY-87: mag=qmc5883l|hmc5883l)",
         {},
         {0x80, 0},
         0x68,
         inv::kInvMpuOptionKeys,
         inv::make_mpu6050},
        {"mpu6500",
         "InvenSense MPU-6500 accel/gyro",
         {},
         {0x80, 0},
         0x68,
         inv::kInvMpuOptionKeys,
         inv::make_mpu6500},
        {"mpu9250",
         "InvenSense MPU-9250 accel/gyro + AK8963 magnetometer",
         {},
         {0x80, 0},
         0x68,
         inv::kInvMpuOptionKeys,
         inv::make_mpu9250},
        {"icm20948",
         "TDK InvenSense ICM-20948 accel/gyro + AK09916 magnetometer",
         {},
         {0x80, 0},
         0x68,
         inv::kIcm20948OptionKeys,
         inv::make_icm20948},
        {"icm42688",
         "TDK InvenSense ICM-42688-P accel/gyro (mag= a mag_table() row on the bus)",
         {},
         {0x80, 0},
         kIcm426xxDefaultAddress,
         kIcm426xxOptionKeys,
         &make_icm42688},
        {"icm42605",
         "TDK InvenSense ICM-42605 accel/gyro (the ICM-42688-P map)",
         {},
         {0x80, 0},
         kIcm426xxDefaultAddress,
         kIcm426xxOptionKeys,
         &make_icm42605},
        {"lsm9ds1", "ST LSM9DS1 accelerometer/gyroscope + magnetometer (2 addresses or 2 CS)",
         kLsm9ds1AgI2cQuirks, kLsm9ds1AgSpiQuirks, kLsm9ds1DefaultAddress, kLsm9ds1OptionKeys,
         &make_lsm9ds1},
        {"lsm6dso", "ST LSM6DSO accelerometer/gyroscope (mag= a mag_table() row on the bus)",
         kLsm6dsxI2cQuirks, kLsm6dsxSpiQuirks, kLsm6dsxDefaultAddress, kLsm6dsxOptionKeys,
         &make_lsm6dso},
        {"lsm6dsox", "ST LSM6DSOX accelerometer/gyroscope (mag= a mag_table() row on the bus)",
         kLsm6dsxI2cQuirks, kLsm6dsxSpiQuirks, kLsm6dsxDefaultAddress, kLsm6dsxOptionKeys,
         &make_lsm6dsox},
        {"ism330dhcx", "ST ISM330DHCX accelerometer/gyroscope, up to ±4000 dps", kLsm6dsxI2cQuirks,
         kLsm6dsxSpiQuirks, kLsm6dsxDefaultAddress, kLsm6dsxOptionKeys, &make_ism330dhcx},
        {"bno055",
         "Bosch BNO055 9-axis with fusion (mode=amg|ndof; also serial: protocol=bno055)",
         {},
         {},
         0x28,
         kBno055OptionKeys,
         &make_bno055},
    };
    // clang-format on
    return table;
}

const std::vector<MagEntry>& mag_table() {
    // clang-format off  (a table: one row per line)
    static const std::vector<MagEntry> table = {
        // rows: {name, i2c_address, quirks, make}
        {"ak8963", 0x0c, {}, inv::make_ak8963},
        {"ak09916", 0x0c, {}, inv::make_ak09916},
        {"qmc5883l", qmc5883l::kI2cAddress, {}, &make_qmc5883l},
        {"hmc5883l", hmc5883l::kI2cAddress, {}, &make_hmc5883l},
        {"lis3mdl", lis3mdl::kAddrHigh, {0x00, lis3mdl::kAutoInc}, &make_lis3mdl},
        {"lis3mdl_1c", lis3mdl::kAddrLow, {0x00, lis3mdl::kAutoInc}, &make_lis3mdl},
        {"lis2mdl", lis2mdl::kAddr, {}, &make_lis2mdl},
        {"mmc5983ma", mmc5983ma::kAddr, {}, &make_mmc5983ma},
    };
    // clang-format on
    return table;
}

namespace {
template <class Entry>
const Entry& find_in(const std::vector<Entry>& table, const std::string& name, const char* what) {
    for (const auto& e : table)
        if (name == e.name) return e;
    const std::string known = join(table, ", ", [](const Entry& e) { return e.name; });
    throw DeviceError("unknown " + std::string(what) + " '" + name +
                      "' (known: " + (known.empty() ? "none" : known) + ")");
}
}  // namespace

const ChipEntry& find_chip(const std::string& name) { return find_in(chip_table(), name, "chip"); }
const MagEntry& find_mag(const std::string& name) {
    return find_in(mag_table(), name, "magnetometer");
}

}  // namespace imud::chips
