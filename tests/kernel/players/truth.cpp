#include "tests/kernel/players/truth.hpp"

#include <cmath>
#include <ctime>
#include <fstream>
#include <stdexcept>

#include "devices/log_csv.hpp"
#include "devices/units.hpp"

namespace imud::kernel_tier {
namespace {
constexpr const char* kColumns[] = {"index",   "pulse_lo_ns", "pulse_hi_ns", "gyr_x",   "gyr_y",
                                    "gyr_z",   "acc_x",       "acc_y",       "acc_z",   "mag_x",
                                    "mag_y",   "mag_z",       "temp_c",      "gyr_tol", "acc_tol",
                                    "mag_tol", "temp_tol"};
constexpr std::size_t kNumColumns = sizeof kColumns / sizeof kColumns[0];
}  // namespace

TruthSample trajectory(std::uint64_t index) {
    TruthSample s;
    s.index = index;
    const double k = static_cast<double>(index);
    for (std::size_t i = 0; i < 3; ++i) {
        const double phase = 2.1 * static_cast<double>(i);
        s.gyr[i] = 1.5 * std::sin(0.9 * k + phase);                     // ≤ 86 °/s
        s.acc[i] = 0.6 * kStandardGravity * std::cos(0.7 * k + phase);  // ≤ 0.6 g
    }
    s.mag = {30.0 * std::cos(0.01 * k), 30.0 * std::sin(0.01 * k), -24.0};  // 0.3 µT per sample
    s.temp_c = 25.0 + 2.0 * std::sin(0.05 * k);
    return s;
}

TruthWriter::TruthWriter(const std::string& path) : f_(std::fopen(path.c_str(), "w")) {
    if (!f_) throw std::runtime_error("cannot create " + path);
    for (std::size_t i = 0; i < kNumColumns; ++i)
        std::fprintf(f_, "%s%c", kColumns[i], i + 1 < kNumColumns ? ',' : '\n');
    std::fflush(f_);
}

TruthWriter::~TruthWriter() { std::fclose(f_); }

void TruthWriter::write(const TruthSample& s) {
    std::fprintf(f_, "%llu,%lld,%lld", static_cast<unsigned long long>(s.index),
                 static_cast<long long>(s.pulse_lo_ns), static_cast<long long>(s.pulse_hi_ns));
    for (const Vec3d* v : {&s.gyr, &s.acc, &s.mag})
        for (double x : *v) std::fprintf(f_, ",%.9g", x);
    std::fprintf(f_, ",%.9g,%.9g,%.9g,%.9g,%.9g\n", s.temp_c, s.gyr_tol, s.acc_tol, s.mag_tol,
                 s.temp_tol);
    std::fflush(f_);
}

std::vector<TruthSample> read_truth(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw LogError(path + ": cannot open");
    CsvReader csv(in, path);
    std::size_t col[kNumColumns];
    for (std::size_t i = 0; i < kNumColumns; ++i) {
        const auto c = csv.column(kColumns[i]);
        if (!c) throw csv.error(1, std::string("no column ") + kColumns[i]);
        col[i] = *c;
    }
    std::vector<TruthSample> out;
    std::vector<double> row;
    while (csv.next(row)) {
        TruthSample s;
        s.index = static_cast<std::uint64_t>(row[col[0]]);
        s.pulse_lo_ns = static_cast<std::int64_t>(row[col[1]]);
        s.pulse_hi_ns = static_cast<std::int64_t>(row[col[2]]);
        for (std::size_t i = 0; i < 3; ++i) {
            s.gyr[i] = row[col[3 + i]];
            s.acc[i] = row[col[6 + i]];
            s.mag[i] = row[col[9 + i]];
        }
        s.temp_c = row[col[12]];
        s.gyr_tol = row[col[13]];
        s.acc_tol = row[col[14]];
        s.mag_tol = row[col[15]];
        s.temp_tol = row[col[16]];
        out.push_back(s);
    }
    return out;
}

std::int64_t monotonic_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace imud::kernel_tier
