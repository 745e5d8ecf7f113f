// mount / mag_mount in imud.conf and in device URIs: read, checked, combined, and a
// non-rotation refused with FILE:LINE:COL, the device and the matrix.
#include "daemon/mount_config.hpp"

#include <gtest/gtest.h>

#include "daemon/config.hpp"

namespace imud {
namespace {

std::string mount_error_of(const std::string& text) {
    try {
        check_device_mounts(parse_config(text, "imud.conf"));
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(MountConfig, ReadsMatricesAndPresets) {
    const Config c = parse_config(R"(
[[device]]
uri = "sim:"
mount = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
mag_mount = "upside-down"
[[device]]
uri = "sim:?seed=2"
mount = "0,1,0, 1,0,0, 0,0,-1"
[[device]]
uri = "sim:?seed=3"
)",
                                  "imud.conf");
    ASSERT_EQ(c.devices.size(), 3u);
    EXPECT_EQ(c.devices[0].mount, parse_mount("rot-z-90"));
    EXPECT_EQ(c.devices[0].mag_mount, parse_mount("upside-down"));
    EXPECT_EQ(c.devices[1].mount, parse_mount("x-forward-z-down"));
    EXPECT_FALSE(c.devices[2].mount);
    const Mount m = device_mount(c.devices[0]);
    EXPECT_EQ(m.imu, parse_mount("rot-z-90"));
    EXPECT_EQ(m.mag, parse_mount("upside-down"));
    EXPECT_TRUE(device_mount(c.devices[2]).identity());
    EXPECT_NO_THROW(check_device_mounts(c));
}

TEST(MountConfig, UriMountAndMagFollowingIt) {
    DeviceConfig d;
    d.uri = "sim:?mount=rot-z-180";
    const Mount m = device_mount(d);
    EXPECT_EQ(m.imu, parse_mount("rot-z-180"));
    EXPECT_EQ(m.mag, m.imu) << "without mag_mount the magnetometer turns with the sensor";
    d.mount = parse_mount("identity");
    EXPECT_THROW(device_mount(d), MountError) << "given twice";
}

TEST(MountConfig, NonRotationsAreRefusedWithTheirPlace) {
    const std::string scaled = mount_error_of(R"([[device]]
uri = "sim:"
mount = [[2, 0, 0], [0, 1, 0], [0, 0, 1]]
)");
    EXPECT_NE(scaled.find("imud.conf:3:9: key 'device[0].mount': [[2,0,0],[0,1,0],[0,0,1]] is "
                          "not a rotation"),
              std::string::npos)
        << scaled;
    const std::string mirror =
        mount_error_of("[[device]]\nuri = \"sim:\"\nmag_mount = \"-1,0,0,0,1,0,0,0,1\"\n");
    EXPECT_NE(mirror.find("device[0].mag_mount"), std::string::npos) << mirror;
    EXPECT_NE(mirror.find("(a reflection)"), std::string::npos) << mirror;
    EXPECT_NE(mount_error_of("[[device]]\nuri = \"sim:\"\nmount = [[1, 0, 0], [0, 1, 0]]\n")
                  .find("expected 3 rows"),
              std::string::npos);
    EXPECT_NE(mount_error_of("[[device]]\nuri = \"sim:\"\nmount = [[1, 0], [0, 1, 0], [0, 0, 1]]\n")
                  .find("row 1: expected 3 numbers"),
              std::string::npos);
    EXPECT_NE(mount_error_of(
                  "[[device]]\nuri = \"sim:\"\nmount = [[1, 0, \"0\"], [0, 1, 0], [0, 0, 1]]\n")
                  .find("row 1: expected a number"),
              std::string::npos);
    EXPECT_NE(
        mount_error_of("[[device]]\nuri = \"sim:\"\nmount = [[nan, 0, 0], [0, 1, 0], [0, 0, 1]]\n")
            .find("an element is not finite"),
        std::string::npos);
    EXPECT_NE(mount_error_of("[[device]]\nuri = \"sim:\"\nmount = 1\n").find("expected [["),
              std::string::npos);
    EXPECT_NE(
        mount_error_of("[[device]]\nuri = \"sim:\"\nmount = \"sideways\"\n").find("unknown preset"),
        std::string::npos);
}

TEST(MountConfig, AUriNonRotationNamesTheDevice) {
    const std::string e = mount_error_of(R"([[device]]
uri = "sim:?mount=1,0,0,0,1,0,0,0,2"
name = "desk"
)");
    EXPECT_NE(e.find("device desk (sim:?mount=1,0,0,0,1,0,0,0,2): bad device URI"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("[[1,0,0],[0,1,0],[0,0,2]] is not a rotation"), std::string::npos) << e;
    // A URI that does not parse is the device's own problem, reported when it opens.
    EXPECT_EQ(mount_error_of("[[device]]\nuri = \"no-colon\"\n"), "");
}

}  // namespace
}  // namespace imud
