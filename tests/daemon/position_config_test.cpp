// [position] in imud.conf and a device's own declination: values, and errors at FILE:LINE:COL.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "daemon/config.hpp"
#include "daemon/declination.hpp"

namespace {

using imud::ConfigError;
using imud::parse_config;

std::string error_of(const std::string& text) {
    try {
        parse_config(text, "imud.conf");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(PositionConfig, AFixedPlace) {
    const auto c = parse_config("[position]\nlat = 52.5\nlon = 13.4\nheight_m = 40\n", "x");
    EXPECT_TRUE(c.position.fixed());
    EXPECT_DOUBLE_EQ(c.position.lat_deg, 52.5);
    EXPECT_DOUBLE_EQ(c.position.lon_deg, 13.4);
    EXPECT_DOUBLE_EQ(c.position.height_m, 40);
    EXPECT_TRUE(c.position.gpsd.empty());
}

TEST(PositionConfig, Gpsd) {
    const auto c = parse_config("[position]\ngpsd = \"127.0.0.1:2947\"\n", "x");
    EXPECT_FALSE(c.position.fixed());
    EXPECT_EQ(c.position.gpsd, "127.0.0.1:2947");
}

TEST(PositionConfig, NoneByDefault) {
    const auto c = parse_config("", "x");
    EXPECT_FALSE(c.position.fixed());
    EXPECT_TRUE(c.position.gpsd.empty());
}

TEST(PositionConfig, ErrorsNameThePlaceAndTheKey) {
    EXPECT_EQ(error_of("[position]\nlat = 91\nlon = 0\n"),
              "imud.conf:2:7: key 'position.lat': out of range [-90, 90]");
    EXPECT_NE(error_of("[position]\nlat = 10\n").find("give both lat and lon"), std::string::npos);
    EXPECT_NE(error_of("[position]\nlat = 1\nlon = 2\ngpsd = \"localhost:2947\"\n")
                  .find("imud.conf:4:8: key 'position.gpsd': give lat/lon or gpsd, not both"),
              std::string::npos);
    EXPECT_NE(error_of("[position]\ngpsd = \"localhost\"\n").find("'position.gpsd': 'localhost'"),
              std::string::npos);
    EXPECT_NE(error_of("[position]\n").find("expected lat and lon, or gpsd"), std::string::npos);
    EXPECT_NE(error_of("[position]\nlat = 1\nlon = 2\naltitude = 3\n").find("altitude"),
              std::string::npos);
    EXPECT_NE(error_of("position = 3\n").find("expected a table"), std::string::npos);
}

TEST(PositionConfig, ADevicesOwnDeclination) {
    const auto c = parse_config(
        "[[device]]\nuri = \"sim:\"\ndeclination = -3.5\n[[device]]\nuri = \"sim:?seed=2\"\n", "x");
    ASSERT_EQ(c.devices.size(), 2u);
    EXPECT_DOUBLE_EQ(c.devices[0].declination_deg, -3.5);
    EXPECT_TRUE(std::isnan(c.devices[1].declination_deg));
    EXPECT_EQ(error_of("[[device]]\nuri = \"sim:\"\ndeclination = 200\n"),
              "imud.conf:3:15: key 'device[0].declination': out of range [-180, 180]");
}

TEST(Declination, FromAPositionAndADate) {
    imud::Declination d;
    EXPECT_TRUE(std::isnan(d.radians()));
    EXPECT_EQ(d.describe(), "");
    // NOAA's WMM2025 test value: 2025.0, 89°N 121°W, 28 km: D = -99.77°.
    d.set_position({89, -121, 28000}, 1735689600.0);  // 2025-01-01T00:00:00Z
    EXPECT_NEAR(d.radians() * 180 / 3.141592653589793, -99.77, 0.005);
    EXPECT_NE(d.describe().find("-99.77°"), std::string::npos);
    // Outside the model's dates: an error, and the value stays.
    EXPECT_THROW(d.set_position({10, 10, 0}, 0.0), std::invalid_argument);
    EXPECT_NEAR(d.radians() * 180 / 3.141592653589793, -99.77, 0.005);
}

}  // namespace
