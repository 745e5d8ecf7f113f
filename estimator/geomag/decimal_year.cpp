#include "estimator/geomag/decimal_year.hpp"

#include <chrono>
#include <cmath>

namespace imud::est::geomag {

double decimal_year_from_unix(double unix_s) {
    using namespace std::chrono;
    if (!std::isfinite(unix_s)) return unix_s;
    const duration<double> t{unix_s};
    const sys_days day{floor<days>(floor<seconds>(t))};
    const year_month_day ymd{day};
    const sys_days start{ymd.year() / January / 1};
    const sys_days next{(ymd.year() + years{1}) / January / 1};
    const duration<double> into = t - start.time_since_epoch(), length = next - start;
    return static_cast<int>(ymd.year()) + into / length;
}

}  // namespace imud::est::geomag
