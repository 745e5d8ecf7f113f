// Dates as the World Magnetic Model's decimal years.
#include "estimator/geomag/decimal_year.hpp"

#include <gtest/gtest.h>

namespace {

using imud::est::geomag::decimal_year_from_unix;

TEST(DecimalYear, StartsOfYearsAreWholeNumbers) {
    EXPECT_DOUBLE_EQ(decimal_year_from_unix(0), 1970.0);
    EXPECT_DOUBLE_EQ(decimal_year_from_unix(1735689600), 2025.0);  // 2025-01-01T00:00:00Z
    EXPECT_DOUBLE_EQ(decimal_year_from_unix(1767225600), 2026.0);
}

TEST(DecimalYear, FractionsCountTheYearsOwnLength) {
    // 2028 is a leap year (366 days): noon of 1 July is 182.5 days in.
    EXPECT_NEAR(decimal_year_from_unix(1830297600 + 182 * 86400 + 43200), 2028 + 182.5 / 366,
                1e-12);
    // 2026 has 365 days: the last second is just short of 2027.
    EXPECT_NEAR(decimal_year_from_unix(1798761599), 2027 - 1.0 / (365 * 86400.0), 1e-12);
}

}  // namespace
