// Fuzz target log_csv: the CSV log readers. The first byte chooses the plain CsvReader (with
// parse_only from its bits) or the IMU log reader; what the IMU reader accepts is written back
// with ImuLogWriter (with a time column of text from the input when bit 1 says so) and must read
// back to the same samples.
#include "devices/log_csv.hpp"

#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_util.hpp"

namespace {

using imud::fuzz::Input;

void plain(std::uint8_t mode, const std::string& text) {
    std::istringstream in(text);
    imud::CsvReader r(in, "fuzz.csv");
    if (mode & 2) {
        std::vector<bool> wanted(r.columns().size());
        for (std::size_t i = 0; i < wanted.size(); ++i)
            wanted[i] = ((mode >> (2 + i % 6)) & 1) != 0;
        r.parse_only(std::move(wanted));
    }
    std::vector<double> row;
    while (r.next(row)) {
        FUZZ_CHECK(row.size() == r.columns().size());
        for (std::size_t i = 0; i < row.size(); ++i) FUZZ_CHECK(r.field_col(i) >= 1);
    }
}

bool same_group(const imud::Vec3d& a, const imud::Vec3d& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

void imu(std::uint8_t mode, const std::string& text) {
    std::vector<imud::Sample> got;
    bool with_temp = false;
    try {
        std::istringstream in(text);
        imud::ImuLogReader r(in, "fuzz.csv");
        with_temp = r.has_temp_column();
        imud::Sample s;
        while (r.next(s)) got.push_back(s);
    } catch (const imud::LogError&) {
        return;
    }
    std::ostringstream out;
    imud::ImuLogWriter w(out, with_temp, (mode & 2) != 0);
    // The time column takes only ISO 8601 characters; anything else must not break the row.
    const std::string_view time = std::string_view(text).substr(0, 32);
    for (const auto& s : got) w.write(s, time);
    std::istringstream back(out.str());
    imud::ImuLogReader r(back, "rewritten.csv");  // a LogError here escapes: a finding
    imud::Sample s;
    for (const auto& g : got) {
        FUZZ_CHECK(r.next(s));
        // Flags the reader sets from the columns the writer always writes (mag: all or none).
        std::uint8_t expect = g.valid;
        if (!with_temp) expect &= static_cast<std::uint8_t>(~imud::kHasTemp);
        FUZZ_CHECK(s.valid == expect);
        if (s.has(imud::kHasGyr)) FUZZ_CHECK(same_group(s.gyr, g.gyr));
        if (s.has(imud::kHasAcc)) FUZZ_CHECK(same_group(s.acc, g.acc));
        if (s.has(imud::kHasMag)) FUZZ_CHECK(same_group(s.mag, g.mag));
        // t_s has 9 decimals; the double it parses to is exact to ~1 ulp of t*1e9.
        const double tol = 1 + std::fabs(static_cast<double>(g.t_ns)) * 1e-15;
        FUZZ_CHECK(std::fabs(static_cast<double>(s.t_ns - g.t_ns)) <= tol);
    }
    FUZZ_CHECK(!r.next(s));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in(data, size);
    const std::uint8_t mode = in.byte();
    const auto body = in.rest();
    const std::string text(body.begin(), body.end());
    if (mode & 1) {
        imu(mode, text);
        return 0;
    }
    try {
        plain(mode, text);
    } catch (const imud::LogError&) {
    }
    return 0;
}
