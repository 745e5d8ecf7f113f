// The [position] table of imud.conf: where imud is, for the declination that turns magnetic
// headings into true ones. Either a fixed place (lat, lon, height_m) or a running gpsd to
// read fixes from (gpsd = "HOST:PORT"), not both.
#pragma once

#include <cmath>
#include <string>

#include <toml++/toml.h>

namespace imud {

struct PositionConfig {
    double lat_deg = NAN, lon_deg = NAN;  ///< NaN: no fixed position
    double height_m = 0;                  ///< above the WGS-84 ellipsoid
    std::string gpsd;                     ///< "127.0.0.1:2947"; "" = not from gpsd
    bool fixed() const { return std::isfinite(lat_deg); }
    bool operator==(const PositionConfig& o) const {
        auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
        return same(lat_deg, o.lat_deg) && same(lon_deg, o.lon_deg) && height_m == o.height_m &&
               gpsd == o.gpsd;
    }
};

/// Parses [position]; throws ConfigError naming FILE:LINE:COL and the key.
PositionConfig parse_position_config(const std::string& source, const toml::node& n);

}  // namespace imud
