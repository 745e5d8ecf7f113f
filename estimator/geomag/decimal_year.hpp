// A date as the decimal year the World Magnetic Model takes (2026.5 ≈ 2 July 2026, UTC).
// Pure: the caller reads the clock.
#pragma once

namespace imud::est::geomag {

/// `unix_s` seconds since 1970-01-01T00:00:00Z as the year plus the elapsed fraction of it
/// (leap years have 366 days; leap seconds are ignored, as POSIX time does).
double decimal_year_from_unix(double unix_s);

}  // namespace imud::est::geomag
