// Shared by the offline commands (process, evaluate, cut, calibrate-mag, paper-table):
// opening files ('-' = stdin/stdout), reading whole logs, fast CSV number output, and turning
// parser errors into imuctl::Failure with the right exit code.
#pragma once

#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "devices/log_csv.hpp"
#include "devices/sample.hpp"
#include "tools/imuctl/commands.hpp"

namespace imuctl {

/// A file to read, or stdin for "-". Failure(kInputError) naming the path if it cannot be opened.
class InputFile {
public:
    explicit InputFile(const std::string& path);
    std::istream& stream() { return *in_; }
    /// What errors call it: the path, or "<stdin>".
    const std::string& name() const { return name_; }

private:
    std::unique_ptr<std::istream> file_;  // plain, or .gz (devices/log_file.hpp)
    std::istream* in_;
    std::string name_;
};

/// A file to write, or stdout for "-". finish() flushes and reports write errors (disk full).
class OutputFile {
public:
    explicit OutputFile(const std::string& path);
    std::ostream& stream() { return *out_; }
    /// Throws Failure(kInputError) if anything could not be written.
    void finish();

private:
    std::ofstream file_;
    std::ostream* out_;
    std::string name_;
};

/// An IMU log read completely (offline commands need the whole file: median rate, segments).
struct ImuLog {
    std::string name;    ///< path as given
    std::string format;  ///< "imud" or "fusion"
    bool has_mag = false;
    std::vector<imud::Sample> samples;
};

/// Reads an ImuLogReader file; LogError becomes Failure(kInputError) with file:line:col.
ImuLog read_imu_log(const std::string& path);
/// After the last row: says on stderr that a torn last line (a crashed writer's) was skipped.
void report_torn_line(const imud::ImuLogReader& reader);

/// A numeric CSV read completely, column-wise (evaluate and cut need random access by row).
struct CsvTable {
    std::string name;                       ///< path as given
    std::vector<std::string> columns;       ///< header names
    std::vector<std::vector<double>> data;  ///< data[column][row]; empty for columns not loaded
    std::vector<std::size_t> lines;         ///< file line of each row, for error messages

    std::size_t rows() const { return lines.size(); }
    /// The loaded column `name` (must be one of the required ones).
    const std::vector<double>& col(std::string_view name) const;
    std::size_t index(std::string_view name) const;
    /// Failure(kInputError) "name:line:col: what" for row `row` and column `column`.
    Failure error_at(std::size_t row, std::string_view column, const std::string& what) const;
};

/// Reads a CSV file; each of `required` must be a column (else Failure(kInputError) naming
/// every missing one). With `all_columns` false only the required columns are converted.
CsvTable read_csv_table(const std::string& path, const std::vector<std::string>& required,
                        bool all_columns);

/// Median sample interval [s] of strictly increasing time stamps; 0 if there are none.
double median_dt_s(const std::vector<imud::Sample>& samples);

/// Appends a CSV number: shortest round-trip text, "nan" for NaN.
void append_number(std::string& out, double v);
/// Appends seconds exactly from integer ns, without trailing zeros ("12.0035", "-0.5", "3.0").
void append_seconds(std::string& out, std::int64_t t_ns);
/// Seconds parsed from a CSV as integer ns, the key rows are matched by.
std::int64_t seconds_to_ns(double t_s);

}  // namespace imuctl
