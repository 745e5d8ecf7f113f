// The device's own attitude: a second ATT line with "att_source":"device" after imud's, only
// when the device gave one (finite); imud's own ATT has no att_source.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ipc/messages.hpp"
#include "tests/ipc/test_support.hpp"

namespace imud::ipc {
namespace {

std::vector<nlohmann::json> lines_of(const std::string& text) {
    std::vector<nlohmann::json> out;
    for (std::size_t b = 0, e; (e = text.find('\n', b)) != std::string::npos; b = e + 1)
        out.push_back(nlohmann::json::parse(text.substr(b, e - b)));
    EXPECT_EQ(text.back(), '\n');
    return out;
}

TEST(DeviceAtt, OnlyImudsAttWithoutADeviceQuaternion) {
    const SampleReport r = test::sample("i2c-1", 7);
    const auto lines = lines_of(encode(r, Stream::attitude));
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_FALSE(lines[0].contains("att_source"));
}

TEST(DeviceAtt, SecondLineCarriesTheDevicesQuaternion) {
    SampleReport r = test::sample("i2c-1", 7);
    r.has_device_quat = true;
    r.device_quat = {0.5, -0.5, 0.5, 0.5};
    const auto lines = lines_of(encode(r, Stream::attitude));
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_FALSE(lines[0].contains("att_source"));
    const auto& d = lines[1];
    EXPECT_EQ(d.at("class"), "ATT");
    EXPECT_EQ(d.at("att_source"), "device");
    EXPECT_EQ(d.at("device"), "i2c-1");
    EXPECT_EQ(d.at("seq"), 7);
    EXPECT_EQ(d.at("t_ns"), lines[0].at("t_ns"));
    EXPECT_DOUBLE_EQ(d.at("quat").at("w").get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(d.at("quat").at("x").get<double>(), -0.5);
    EXPECT_FALSE(d.contains("heading"));  // nothing derived in imud's frame
    // Other streams are one line as before.
    EXPECT_EQ(lines_of(encode(r, Stream::raw)).size(), 1u);
}

TEST(DeviceAtt, ANonFiniteDeviceQuaternionSendsNoSecondLine) {
    SampleReport r = test::sample("i2c-1", 1);
    r.has_device_quat = true;
    r.device_quat = {NAN, 0, 0, 0};
    const auto lines = lines_of(encode(r, Stream::attitude));
    EXPECT_EQ(lines.size(), 1u);
}

}  // namespace
}  // namespace imud::ipc
