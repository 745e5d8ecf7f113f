// Mount rotations: presets, the nine-number form, the rotation check, composition, and the
// URI keys every scheme takes.
#include "devices/mount.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "devices/common_keys.hpp"
#include "devices/registry.hpp"

namespace imud {
namespace {

std::string mount_error(const std::string& text) {
    try {
        parse_mount(text);
    } catch (const MountError& e) {
        return e.what();
    }
    return "";
}

void expect_vec(const Vec3d& got, const Vec3d& want) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << "axis " << i;
}

TEST(Mount, EveryPresetIsARotation) {
    ASSERT_GE(mount_presets().size(), 10u);
    for (const MountPreset& p : mount_presets()) {
        EXPECT_FALSE(rotation_problem(p.m)) << p.name << ": " << *rotation_problem(p.m);
        EXPECT_EQ(parse_mount(p.name), p.m) << p.name;
    }
    EXPECT_TRUE(is_identity(parse_mount("identity")));
}

// Body frame: x right, y forward, z up. Column j of M is where sensor axis j points.
TEST(Mount, PresetsPointTheSensorAxesAsDocumented) {
    const Mat3 fwd = parse_mount("x-forward-z-up");
    expect_vec(rotate(fwd, {1, 0, 0}), {0, 1, 0});   // x forward
    expect_vec(rotate(fwd, {0, 1, 0}), {-1, 0, 0});  // y left
    expect_vec(rotate(fwd, {0, 0, 1}), {0, 0, 1});   // z up
    EXPECT_EQ(fwd, parse_mount("rot-z-90"));
    const Mat3 frd = parse_mount("x-forward-z-down");
    expect_vec(rotate(frd, {1, 0, 0}), {0, 1, 0});
    expect_vec(rotate(frd, {0, 1, 0}), {1, 0, 0});
    expect_vec(rotate(frd, {0, 0, 1}), {0, 0, -1});
    const Mat3 flip = parse_mount("upside-down");
    expect_vec(rotate(flip, {0, 1, 0}), {0, 1, 0});
    expect_vec(rotate(flip, {0, 0, 1}), {0, 0, -1});
    // Right-hand rule: 90° about x takes y to z.
    expect_vec(rotate(parse_mount("rot-x-90"), {0, 1, 0}), {0, 0, 1});
    expect_vec(rotate(parse_mount("rot-y-90"), {0, 0, 1}), {1, 0, 0});
    expect_vec(rotate(parse_mount("rot-z-270"), {1, 0, 0}), {0, -1, 0});
}

TEST(Mount, NineNumbersAreRowMajor) {
    const Mat3 m = parse_mount("0,-1,0, 1,0,0, 0,0,1");
    EXPECT_EQ(m, parse_mount("rot-z-90"));
    // Three decimals pass the 1e-3 check: a 45° turn about z as people write it.
    EXPECT_NO_THROW(parse_mount("0.7071,-0.7071,0,0.7071,0.7071,0,0,0,1"));
}

TEST(Mount, NonRotationsAreRefusedWithTheMatrix) {
    const std::string scaled = mount_error("2,0,0,0,2,0,0,0,2");
    EXPECT_NE(scaled.find("[[2,0,0],[0,2,0],[0,0,2]] is not a rotation"), std::string::npos)
        << scaled;
    EXPECT_NE(scaled.find("row 1 has length 2"), std::string::npos) << scaled;
    const std::string mirror = mount_error("-1,0,0,0,1,0,0,0,1");
    EXPECT_NE(mirror.find("determinant -1 (a reflection)"), std::string::npos) << mirror;
    const std::string skew = mount_error("1,0,0,0.6,0.8,0,0,0,1");
    EXPECT_NE(skew.find("rows 1 and 2 are not orthogonal"), std::string::npos) << skew;
    const std::string eight = mount_error("1,0,0,0,1,0,0,0");
    EXPECT_NE(eight.find("expected 9 numbers"), std::string::npos) << eight;
    EXPECT_NE(eight.find("got 8"), std::string::npos) << eight;
    EXPECT_NE(mount_error("1,0,0,0,1,0,0,0,1,0").find("got 10"), std::string::npos);
    const std::string nan = mount_error("nan,0,0,0,1,0,0,0,1");
    EXPECT_NE(nan.find("item 1 'nan' is not a finite number"), std::string::npos) << nan;
    EXPECT_NE(mount_error("1,0,0,0,1,0,0,0,x").find("item 9 'x'"), std::string::npos);
    const std::string typo = mount_error("rot-z-45");
    EXPECT_NE(typo.find("unknown preset"), std::string::npos) << typo;
    EXPECT_NE(typo.find("rot-z-90"), std::string::npos) << "lists the presets: " << typo;
    Mat3 m = kIdentityMat3;
    m[1][1] = NAN;
    EXPECT_TRUE(rotation_problem(m));
    // Just outside the tolerance.
    EXPECT_NE(mount_error("1.002,0,0,0,1,0,0,0,1"), "");
}

TEST(Mount, ComposesAsMatrixProduct) {
    const Mat3 z90 = parse_mount("rot-z-90");
    EXPECT_EQ(multiply(z90, z90), parse_mount("rot-z-180"));
    EXPECT_TRUE(is_identity(multiply(z90, parse_mount("rot-z-270"))));
    // An IIO mount_matrix first, then the user's: the user's turn comes last.
    const Mat3 both = multiply(z90, parse_mount("upside-down"));
    expect_vec(rotate(both, {0, 0, 1}), {0, 0, -1});
    expect_vec(rotate(both, {0, 1, 0}), rotate(z90, {0, 1, 0}));
}

TEST(Mount, AppliesToAccGyroAndItsOwnMatrixToMag) {
    Sample s;
    s.acc = {1, 2, 3};
    s.gyr = {4, 5, 6};
    s.mag = {7, 8, 9};
    s.seq = 42;
    const Mount same = Mount::of(parse_mount("rot-z-90"), std::nullopt);
    const Sample a = same.apply(s);
    expect_vec(a.acc, {-2, 1, 3});
    expect_vec(a.gyr, {-5, 4, 6});
    expect_vec(a.mag, {-8, 7, 9});
    EXPECT_EQ(a.seq, 42u);
    const Mount own_mag = Mount::of(parse_mount("rot-z-90"), parse_mount("upside-down"));
    const Sample b = own_mag.apply(s);
    expect_vec(b.acc, {-2, 1, 3});
    expect_vec(b.mag, {-7, 8, -9});
    EXPECT_TRUE(Mount{}.identity());
    EXPECT_FALSE(own_mag.identity());
    EXPECT_FALSE(Mount::of(std::nullopt, parse_mount("rot-x-90")).identity());
}

TEST(MountUri, EverySchemeTakesMountKeys) {
    const DeviceUri u = DeviceUri::parse("sim:?rate=100&mount=rot-z-90&mag_mount=identity");
    EXPECT_EQ(uri_mount(u), parse_mount("rot-z-90"));
    EXPECT_EQ(uri_mag_mount(u), kIdentityMat3);
    const DeviceUri bare = without_common_keys(u);
    EXPECT_EQ(bare.query.size(), 1u);
    EXPECT_EQ(bare.text, u.text) << "messages still show the whole URI";
    EXPECT_FALSE(uri_mount(DeviceUri::parse("sim:?rate=100")));
    // The backend's own key check does not see them.
    EXPECT_NO_THROW(make_device("sim:?mount=0,-1,0,1,0,0,0,0,1"));
    EXPECT_NO_THROW(make_device("replay:/nonexistent.csv?mag_mount=upside-down"));
}

TEST(MountUri, ANonRotationNamesTheUriKeyAndMatrix) {
    try {
        make_device("sim:?mount=1,0,0,0,1,0,0,0,-1");
        FAIL() << "a reflection was taken";
    } catch (const UriError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("bad device URI 'sim:?mount=1,0,0,0,1,0,0,0,-1': mount: "
                           "[[1,0,0],[0,1,0],[0,0,-1]] is not a rotation"),
                  std::string::npos)
            << msg;
    }
    EXPECT_THROW(make_device("sim:?mag_mount=rot-q-90"), UriError);
}

}  // namespace
}  // namespace imud
