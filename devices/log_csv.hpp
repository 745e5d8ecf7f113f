// CSV logs of IMU samples: a fast, strict reader for numeric CSV files, the IMU log format on
// top of it (what `imuctl record` writes, `replay:` and `imuctl process` read) and its writer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "devices/sample.hpp"

namespace imud {

/// Any malformed log. what() is "file:LINE:COL: what is wrong" (1-based line and byte column).
class LogError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A CSV file of numbers with one header row; 'nan'/'NaN'/empty = NaN. Streaming, line by line.
///
/// Accepted: comma separator, LF or CRLF line ends, a UTF-8 BOM, spaces around fields and
/// names, blank lines (skipped). Numbers are what std::from_chars accepts (plus a leading '+'),
/// so 'inf' parses too; callers that need finite values check. Rejected with a LogError:
/// an empty file, an empty or duplicate column name, a row with the wrong number of fields,
/// a field that is not a number, a line longer than kMaxLineBytes.
class CsvReader {
public:
    /// Longest accepted line [bytes]; a longer one is an error, not a huge allocation.
    static constexpr std::size_t kMaxLineBytes = 1u << 20;

    /// Reads and validates the header. `source_name` prefixes every error. Throws LogError.
    CsvReader(std::istream& in, std::string source_name);

    const std::vector<std::string>& columns() const { return columns_; }
    /// Index of the column named exactly `name`, if there is one.
    std::optional<std::size_t> column(std::string_view name) const;

    /// Reads the next data row into `row` (resized to columns().size()). False at EOF.
    /// Throws LogError naming line and column.
    bool next(std::vector<double>& row);

    /// 1-based number of the line read last (the header is line 1).
    std::size_t line() const { return line_no_; }
    const std::string& source_name() const { return source_; }

    /// Only the marked columns are converted by next(); the others are still counted (the
    /// row must have the right number of fields) but left NaN. For readers that use a few
    /// columns of a wide file. `wanted.size()` must equal columns().size().
    void parse_only(std::vector<bool> wanted);

    /// 1-based byte column where field `index` of the row read last starts.
    std::size_t field_col(std::size_t index) const;

    /// Builds "source:line:col: what" for errors found by users of this reader.
    LogError error(std::size_t col, const std::string& what) const;

    /// A torn last line: the file's final line had no newline and did not parse (a writer cut
    /// off by a crash or power loss). next() then ended the file instead of throwing; this is
    /// the error it would have thrown ("" when the file ended cleanly).
    const std::string& torn_last_line() const { return torn_; }

private:
    void parse_row(std::string_view text, std::vector<double>& row);
    void skip_rest_of_line();
    bool read_line(std::string_view& out);  // false at EOF
    bool fill();                            // more bytes into buf_; false at EOF

    std::istream& in_;
    std::string source_;
    std::vector<std::string> columns_;
    std::vector<std::uint8_t> wanted_;  // 1 = parse; empty = all (bytes: faster than vector<bool>)
    std::vector<std::size_t> field_cols_;  // of the row read last
    std::vector<char> buf_;
    std::size_t begin_ = 0, end_ = 0;  // unread bytes are buf_[begin_, end_)
    bool eof_ = false;
    bool unterminated_ = false;  // the line read last ended at EOF without '\n'
    std::size_t line_no_ = 0;
    std::string torn_;
};

/// The IMU log format: columns t_s, gyr_{x,y,z}_rad_s, acc_{x,y,z}_m_s2, mag_{x,y,z}_uT
/// [, temp_c] in any order, other columns ignored (they need not be numbers: the writer's
/// `time` is text); or the Fusion example header (Time (s), Gyroscope X (deg/s),
/// Accelerometer X (g), Magnetometer X (uT) ...) converted to SI (1 g = 9.80665 m/s²). Mag
/// columns optional (then no kHasMag); all three or none.
///
/// Per row: a group (gyr, acc, mag, temp) whose fields are all finite sets its valid bit; a
/// NaN/empty group leaves it clear (that is how the writer stores "no fresh reading").
/// t_s must be finite and never decrease (equal stamps are allowed). A file without any
/// data row is an error.
class ImuLogReader {
public:
    /// Throws LogError (missing/duplicate column, unknown format, bad header).
    ImuLogReader(std::istream& in, std::string source_name);

    /// t_ns = t_s*1e9 (rounded), seq = data row index from 0, valid bits set. False at EOF.
    bool next(Sample& s);
    /// "imud" or "fusion".
    std::string format() const { return fusion_ ? "fusion" : "imud"; }
    std::size_t line() const { return csv_.line(); }
    bool has_mag_columns() const { return has_mag_; }
    bool has_temp_column() const { return has_temp_; }
    /// Builds "source:line:col: what" at the current line (col 1).
    LogError error(const std::string& what) const { return csv_.error(1, what); }
    /// The skipped torn last line's error, "" when none (CsvReader::torn_last_line).
    const std::string& torn_last_line() const { return csv_.torn_last_line(); }

private:
    bool read_row(Sample& s);
    void map_imud_columns();
    void map_fusion_columns();
    std::size_t require(std::string_view name, std::vector<std::string>& missing) const;

    CsvReader csv_;
    bool fusion_ = false;
    bool has_mag_ = false, has_temp_ = false;
    std::size_t t_col_ = 0;
    std::size_t gyr_col_[3]{}, acc_col_[3]{}, mag_col_[3]{};
    std::size_t temp_col_ = 0;
    double gyr_scale_ = 1, acc_scale_ = 1;  // file units -> rad/s, m/s²
    std::vector<double> row_;
    std::uint64_t rows_ = 0;
    std::uint64_t rejected_ = 0;  // rows refused (so "no data rows" can say they were there)
    std::string first_rejected_;
    double last_t_ = 0;
};

/// Writes the imud IMU format: header t_s,gyr_x_rad_s,...,mag_z_uT[,temp_c][,seq][,time], then
/// one row per sample (`seq`: the sample's own sequence number, for gaps; readers ignore it). t_s
/// is written exactly from t_ns (9 decimals); values as shortest round-trip numbers; a group
/// without its valid bit is written as 'nan'. `time` is the sample's wall-clock time as text (the
/// protocol's ISO 8601 "time", e.g. 2026-12-21T17:10:03.123456Z), empty when unknown; ImuLogReader
/// ignores it like any other extra column.
class ImuLogWriter {
public:
    /// Writes the header immediately (an empty recording is still a valid file).
    explicit ImuLogWriter(std::ostream& out, bool with_temp = true, bool with_time = false,
                          bool with_seq = false);
    /// `time` goes to the time column (when there is one); text that is not an ISO 8601 time
    /// (any character but digits and "-:.TZ") is left out: the field stays one CSV field.
    void write(const Sample& s, std::string_view time = {});

private:
    std::ostream& out_;
    bool with_temp_, with_time_, with_seq_;
};

}  // namespace imud
