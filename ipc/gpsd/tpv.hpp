// gpsd's TPV object (gpsd_json(5)) as a position fix: what imud reads from a running gpsd to
// know where it is (the declination). Outside bytes: never throws, fuzzed (tests/fuzz).
#pragma once

#include <optional>
#include <string_view>

namespace imud::ipc {

struct GpsFix {
    double lat_deg = 0, lon_deg = 0;  ///< WGS-84
    double height_m = 0;              ///< above the ellipsoid (altHAE; else alt, else 0)
    int mode = 0;                     ///< 2 = 2D, 3 = 3D
};

/// One line from gpsd: a fix when it is a TPV with mode 2 or 3 and a finite latitude in
/// [-90, 90] and longitude in [-180, 360]; nothing for anything else (other classes, no fix,
/// bad JSON, absurd numbers).
std::optional<GpsFix> parse_tpv(std::string_view line);

}  // namespace imud::ipc
