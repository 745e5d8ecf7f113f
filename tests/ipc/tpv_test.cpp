// gpsd's TPV lines as position fixes: what counts as a fix, and what is ignored.
#include "ipc/gpsd/tpv.hpp"

#include <gtest/gtest.h>

namespace {

using imud::ipc::parse_tpv;

TEST(Tpv, A3dFixWithHeightAboveTheEllipsoid) {
    const auto f = parse_tpv(
        R"({"class":"TPV","device":"udp://127.0.0.1:5000","mode":3,"time":"2026-12-21T17:00:00.000Z",)"
        R"("lat":52.5,"lon":13.4,"altHAE":85.2,"altMSL":40.1,"alt":40.1,"speed":0.0})");
    ASSERT_TRUE(f);
    EXPECT_EQ(f->mode, 3);
    EXPECT_DOUBLE_EQ(f->lat_deg, 52.5);
    EXPECT_DOUBLE_EQ(f->lon_deg, 13.4);
    EXPECT_DOUBLE_EQ(f->height_m, 85.2);
}

TEST(Tpv, OlderGpsdsAltAndA2dFixWithoutHeight) {
    auto f = parse_tpv(R"({"class":"TPV","mode":3,"lat":-33.9,"lon":151.2,"alt":12.0})");
    ASSERT_TRUE(f);
    EXPECT_DOUBLE_EQ(f->height_m, 12.0);
    f = parse_tpv(R"({"class":"TPV","mode":2,"lat":-33.9,"lon":151.2,"altHAE":500})");
    ASSERT_TRUE(f);
    EXPECT_EQ(f->mode, 2);
    EXPECT_DOUBLE_EQ(f->height_m, 0.0);  // a 2D fix's height is not measured
}

TEST(Tpv, NoFixOtherClassesAndGarbageAreNothing) {
    for (const char* line : {
             R"({"class":"TPV","mode":1})",
             R"({"class":"TPV","mode":0,"lat":1,"lon":2})",
             R"({"class":"TPV","mode":3,"lat":1})",
             R"({"class":"TPV","mode":3,"lat":"52","lon":13})",
             R"({"class":"TPV","mode":3,"lat":95,"lon":13})",
             R"({"class":"TPV","mode":3,"lat":45,"lon":-200})",
             R"({"class":"TPV","mode":3,"lat":1e400,"lon":13})",
             R"({"class":"TPV","mode":"3","lat":1,"lon":2})",
             R"({"class":"SKY","mode":3,"lat":1,"lon":2})",
             R"({"class":"VERSION","release":"3.22"})",
             R"([1,2,3])",
             "not json",
             "",
             R"({"class":"TPV","mode":3,"lat":1,"lon":2)",
         })
        EXPECT_FALSE(parse_tpv(line)) << line;
}

TEST(Tpv, AnAbsurdHeightIsLeftOut) {
    const auto f = parse_tpv(R"({"class":"TPV","mode":3,"lat":1,"lon":2,"altHAE":1e300})");
    ASSERT_TRUE(f);
    EXPECT_DOUBLE_EQ(f->height_m, 0.0);
}

}  // namespace
