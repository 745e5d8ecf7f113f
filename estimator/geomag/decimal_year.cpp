#include "estimator/geomag/decimal_year.hpp"

#include <cmath>

namespace imud::est::geomag {

namespace {

bool is_leap(long long y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Leap years in 1..y (Gregorian), for y >= 0.
long long leaps_through(long long y) { return y / 4 - y / 100 + y / 400; }

// Days from 1970-01-01 to y-01-01 (negative before 1970), for y >= 1.
long long days_before(long long y) {
    return 365 * (y - 1970) + leaps_through(y - 1) - leaps_through(1969);
}

}  // namespace

double decimal_year_from_unix(double unix_s) {
    if (!std::isfinite(unix_s)) return unix_s;
    const double days = std::floor(unix_s / 86400.0);
    // A first guess from the mean year, then at most a step either way.
    auto y = static_cast<long long>(std::floor(1970 + days / 365.2425));
    if (y < 1) y = 1;
    while (y > 1 && static_cast<double>(days_before(y)) > days) --y;
    while (static_cast<double>(days_before(y + 1)) <= days) ++y;
    const double start = static_cast<double>(days_before(y)) * 86400.0;
    const double length = (is_leap(y) ? 366.0 : 365.0) * 86400.0;
    return static_cast<double>(y) + (unix_s - start) / length;
}

}  // namespace imud::est::geomag
