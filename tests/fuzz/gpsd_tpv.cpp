// Fuzz target gpsd_tpv: one line from a gpsd (imud.conf [position] gpsd) through
// ipc::parse_tpv, which must never throw; a fix it returns is a 2D/3D one inside the ranges
// the World Magnetic Model takes, with a finite height.
#include <cmath>
#include <string_view>

#include "ipc/gpsd/tpv.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view line(reinterpret_cast<const char*>(data), size);
    const auto fix = imud::ipc::parse_tpv(line);
    if (!fix) return 0;
    FUZZ_CHECK(fix->mode == 2 || fix->mode == 3);
    FUZZ_CHECK(std::isfinite(fix->lat_deg) && std::fabs(fix->lat_deg) <= 90);
    FUZZ_CHECK(std::isfinite(fix->lon_deg) && fix->lon_deg >= -180 && fix->lon_deg <= 360);
    FUZZ_CHECK(std::isfinite(fix->height_m) && std::fabs(fix->height_m) < 1e6);
    FUZZ_CHECK(fix->mode == 3 || fix->height_m == 0);
    return 0;
}
