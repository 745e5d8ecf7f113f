// ISO 8601 text of a wall-clock time, written without gmtime: the per-sample encoders call it
// for every IMU, ATT and BIAS line, so it is integer arithmetic and fixed-width digits only,
// and each thread keeps the date-and-second text of the last two seconds it wrote.
#pragma once

#include <cstdint>
#include <string>

namespace imud::ipc {

/// Appends `ns` (nanoseconds since 1970-01-01T00:00:00 on its time scale, e.g. CLOCK_REALTIME)
/// as "YYYY-MM-DDThh:mm:ss" plus '.' and `decimals` (1..9) digits of the second, truncated
/// (never rounded up into the next second), plus 'Z' when `utc`. decimals 0: no fraction.
/// Every int64 ns (years 1677..2262) gives four-digit years.
void append_iso8601(std::string& out, std::int64_t ns, int decimals, bool utc);

/// The same as a string.
std::string iso8601(std::int64_t ns, int decimals, bool utc);

}  // namespace imud::ipc
