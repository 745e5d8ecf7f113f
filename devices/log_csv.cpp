#include "devices/log_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>

#include "devices/text.hpp"
#include "devices/units.hpp"

namespace imud {

namespace {

constexpr std::size_t kChunkBytes = 1u << 16;

// A field quoted in an error: short, so a 10 MB field does not become a 10 MB message.
std::string quote(std::string_view s) {
    constexpr std::size_t kMax = 40;
    std::string out = "'";
    out.append(s.substr(0, kMax));
    if (s.size() > kMax) out += "...";
    out += "'";
    return out;
}

// Plain decimals ("-0.0021310", "9.823177") are nearly every field of a log. When the digits
// fit in 2^53 and there are at most 22 decimals, m / 10^k has exact operands, hence is correctly
// rounded (Clinger's fast path): the same value as from_chars, several times faster.
// Parses such a number at the start of [p, last); returns the end of it, or nullptr when the
// text there is anything else (then the caller takes the general path).
const char* parse_plain_decimal(const char* p, const char* last, double& v) {
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const bool neg = p != last && *p == '-';
    if (neg) ++p;
    std::uint64_t m = 0;
    int digits = 0, decimals = 0;
    for (; p != last && static_cast<unsigned char>(*p - '0') < 10; ++p, ++digits)
        m = m * 10 + static_cast<unsigned>(*p - '0');
    if (p != last && *p == '.') {
        ++p;
        for (; p != last && static_cast<unsigned char>(*p - '0') < 10; ++p, ++digits, ++decimals)
            m = m * 10 + static_cast<unsigned>(*p - '0');
    }
    if (digits == 0 || digits > 19 || decimals > 22 || m > (1ull << 53)) return nullptr;
    const double x = static_cast<double>(m) / kPow10[decimals];
    v = neg ? -x : x;
    return p;
}

// Parses one trimmed field; empty = NaN. Returns an error text, or nullptr.
const char* parse_number(std::string_view f, double& v) {
    if (f.empty()) {
        v = NAN;
        return nullptr;
    }
    if (parse_plain_decimal(f.data(), f.data() + f.size(), v) == f.data() + f.size())
        return nullptr;
    const char* first = f.data();
    const char* last = f.data() + f.size();
    // from_chars rejects '+', which other tools write; accept it unless it hides a sign.
    if (*first == '+' && f.size() > 1 && first[1] != '-' && first[1] != '+') ++first;
    const auto r = std::from_chars(first, last, v);
    if (r.ec == std::errc::result_out_of_range) return "number out of range";
    if (r.ec != std::errc() || r.ptr != last) return "not a number";
    return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// CsvReader

CsvReader::CsvReader(std::istream& in, std::string source_name)
    : in_(in), source_(std::move(source_name)) {
    std::string_view header;
    if (!read_line(header)) {
        line_no_ = 1;
        throw error(1, "empty file: a header row is required");
    }
    std::size_t offset = 0;
    // A UTF-8 BOM (spreadsheet exports) is not part of the first name.
    if (header.substr(0, 3) == "\xEF\xBB\xBF") {
        header.remove_prefix(3);
        offset = 3;
    }
    if (trim_blanks(header).empty()) throw error(1, "empty header row: column names are required");
    std::size_t pos = 0;
    while (true) {
        const std::size_t comma = std::min(header.find(',', pos), header.size());
        const std::string_view name = trim_blanks(header.substr(pos, comma - pos));
        if (name.empty())
            throw error(offset + pos + 1,
                        "empty column name (column " + std::to_string(columns_.size() + 1) + ")");
        for (std::size_t i = 0; i < columns_.size(); ++i)
            if (columns_[i] == name)
                throw error(offset + pos + 1, "duplicate column " + quote(name) + " (columns " +
                                                  std::to_string(i + 1) + " and " +
                                                  std::to_string(columns_.size() + 1) + ")");
        columns_.emplace_back(name);
        if (comma == header.size()) break;
        pos = comma + 1;
    }
    field_cols_.resize(columns_.size(), 1);
}

std::optional<std::size_t> CsvReader::column(std::string_view name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i] == name) return i;
    return std::nullopt;
}

void CsvReader::parse_only(std::vector<bool> wanted) {
    if (wanted.size() != columns_.size())
        throw std::invalid_argument("CsvReader::parse_only: one flag per column required");
    wanted_.assign(wanted.begin(), wanted.end());
}

std::size_t CsvReader::field_col(std::size_t index) const {
    return index < field_cols_.size() ? field_cols_[index] : 1;
}

LogError CsvReader::error(std::size_t col, const std::string& what) const {
    return LogError(source_ + ":" + std::to_string(line_no_) + ":" + std::to_string(col) + ": " +
                    what);
}

bool CsvReader::fill() {
    if (eof_) return false;
    // Keep the unread tail, then append one chunk; the buffer only grows up to one max line.
    if (begin_ > 0) {
        std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
    }
    if (buf_.size() < end_ + kChunkBytes) buf_.resize(end_ + kChunkBytes);
    in_.read(buf_.data() + end_, static_cast<std::streamsize>(kChunkBytes));
    const auto n = static_cast<std::size_t>(in_.gcount());
    end_ += n;
    if (!in_) eof_ = true;
    return n > 0;
}

void CsvReader::skip_rest_of_line() {
    for (;;) {
        const void* nl =
            end_ > begin_ ? std::memchr(buf_.data() + begin_, '\n', end_ - begin_) : nullptr;
        if (nl != nullptr) {
            begin_ = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data()) + 1;
            return;
        }
        begin_ = end_;
        if (!fill()) return;
    }
}

bool CsvReader::read_line(std::string_view& out) {
    std::size_t scanned = begin_;  // no '\n' before this index
    unterminated_ = false;
    while (true) {
        // (memchr must not see the null data() of a still empty buffer)
        const void* nl =
            end_ > scanned ? std::memchr(buf_.data() + scanned, '\n', end_ - scanned) : nullptr;
        if (nl != nullptr) {
            const auto p = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data());
            out = std::string_view(buf_.data() + begin_, p - begin_);
            begin_ = p + 1;
            break;
        }
        scanned = end_;
        if (end_ - begin_ > kMaxLineBytes) {
            ++line_no_;
            skip_rest_of_line();  // so that the next call reads the next line, not this one again
            throw error(kMaxLineBytes + 1, "line longer than " + std::to_string(kMaxLineBytes) +
                                               " bytes (not a CSV log?)");
        }
        const std::size_t kept = begin_;
        if (!fill()) {
            if (begin_ == end_) return false;
            out = std::string_view(buf_.data() + begin_, end_ - begin_);  // last line, no '\n'
            begin_ = end_;
            unterminated_ = true;
            break;
        }
        scanned -= kept;  // fill() moved the unread bytes to the front
    }
    ++line_no_;
    if (out.size() > kMaxLineBytes) {
        throw error(kMaxLineBytes + 1, "line longer than " + std::to_string(kMaxLineBytes) +
                                           " bytes (not a CSV log?)");
    }
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    return true;
}

bool CsvReader::next(std::vector<double>& row) {
    std::string_view text;
    do {
        if (!read_line(text)) return false;
    } while (text.empty() || ((text[0] == ' ' || text[0] == '\t') && trim_blanks(text).empty()));
    // (blank lines, often a trailing one, carry no row)
    if (!unterminated_) {
        parse_row(text, row);
        return true;
    }
    // The last line without its newline: complete if it parses, else torn by a crash (the
    // rest of the file is still good, so it ends here instead of failing).
    try {
        parse_row(text, row);
    } catch (const LogError& e) {
        torn_ = e.what();
        return false;
    }
    return true;
}

void CsvReader::parse_row(std::string_view text, std::vector<double>& row) {
    const std::size_t n = columns_.size();
    row.resize(n);
    const char* const base = text.data();
    const char* const end = base + text.size();
    const char* p = base;
    for (std::size_t i = 0;; ++i) {
        const auto pos = static_cast<std::size_t>(p - base);
        if (i >= n) {
            const auto fields = n + 1 + static_cast<std::size_t>(std::count(p, end, ','));
            throw error(pos + 1, "too many fields: expected " + std::to_string(n) + ", found " +
                                     std::to_string(fields));
        }
        field_cols_[i] = pos + 1;
        const char* comma = nullptr;
        if (wanted_.empty() || wanted_[i] != 0) {
            // Fast path: a plain decimal directly followed by the separator (one pass, no copy).
            const char* q = parse_plain_decimal(p, end, row[i]);
            if (q != nullptr && (q == end || *q == ',')) {
                comma = q;
            } else {
                comma = std::find(p, end, ',');
                const std::string_view raw(p, static_cast<std::size_t>(comma - p));
                const std::string_view f = trim_blanks(raw);
                if (const char* why = parse_number(f, row[i]))
                    throw error(
                        pos + 1 + static_cast<std::size_t>(f.data() - raw.data()),
                        std::string(why) + ": " + quote(f) + " in column " + quote(columns_[i]));
            }
        } else {
            row[i] = NAN;
            const void* c = std::memchr(p, ',', static_cast<std::size_t>(end - p));
            comma = c != nullptr ? static_cast<const char*>(c) : end;
        }
        if (comma == end) {
            if (i + 1 < n)
                throw error(text.size() + 1, "too few fields: expected " + std::to_string(n) +
                                                 ", found " + std::to_string(i + 1));
            break;
        }
        p = comma + 1;
    }
}

// ---------------------------------------------------------------------------------------------
// ImuLogReader

namespace {
constexpr const char* kImudGyr[3] = {"gyr_x_rad_s", "gyr_y_rad_s", "gyr_z_rad_s"};
constexpr const char* kImudAcc[3] = {"acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2"};
constexpr const char* kImudMag[3] = {"mag_x_uT", "mag_y_uT", "mag_z_uT"};
constexpr const char* kFusionGyr[3] = {"Gyroscope X (deg/s)", "Gyroscope Y (deg/s)",
                                       "Gyroscope Z (deg/s)"};
constexpr const char* kFusionAcc[3] = {"Accelerometer X (g)", "Accelerometer Y (g)",
                                       "Accelerometer Z (g)"};
constexpr const char* kFusionMag[3] = {"Magnetometer X (uT)", "Magnetometer Y (uT)",
                                       "Magnetometer Z (uT)"};

bool looks_numeric(std::string_view s) {
    double v = 0;
    return !s.empty() && parse_number(s, v) == nullptr;
}

}  // namespace

ImuLogReader::ImuLogReader(std::istream& in, std::string source_name)
    : csv_(in, std::move(source_name)) {
    if (csv_.column("t_s")) {
        map_imud_columns();
    } else if (csv_.column("Time (s)")) {
        fusion_ = true;
        map_fusion_columns();
    } else {
        std::string why =
            "unknown log format: no column 't_s' (imud format) or 'Time (s)' "
            "(Fusion format)";
        if (looks_numeric(csv_.columns().front()))
            why += "; the first line looks like data, but a header row is required";
        throw csv_.error(1, why);
    }
    std::vector<bool> wanted(csv_.columns().size(), false);
    wanted[t_col_] = true;
    for (int a = 0; a < 3; ++a) {
        wanted[gyr_col_[a]] = wanted[acc_col_[a]] = true;
        if (has_mag_) wanted[mag_col_[a]] = true;
    }
    if (has_temp_) wanted[temp_col_] = true;
    csv_.parse_only(std::move(wanted));
}

std::size_t ImuLogReader::require(std::string_view name, std::vector<std::string>& missing) const {
    if (auto c = csv_.column(name)) return *c;
    missing.emplace_back(name);
    return 0;
}

void ImuLogReader::map_imud_columns() {
    std::vector<std::string> missing;
    t_col_ = require("t_s", missing);
    for (int a = 0; a < 3; ++a) gyr_col_[a] = require(kImudGyr[a], missing);
    for (int a = 0; a < 3; ++a) acc_col_[a] = require(kImudAcc[a], missing);
    if (!missing.empty()) throw csv_.error(1, "missing required column(s): " + join(missing));
    std::vector<std::string> mag_missing;
    for (int a = 0; a < 3; ++a) mag_col_[a] = require(kImudMag[a], mag_missing);
    if (mag_missing.size() != 0 && mag_missing.size() != 3)
        throw csv_.error(
            1, "magnetometer columns come as all three or none; missing: " + join(mag_missing));
    has_mag_ = mag_missing.empty();
    if (auto c = csv_.column("temp_c")) {
        has_temp_ = true;
        temp_col_ = *c;
    }
}

void ImuLogReader::map_fusion_columns() {
    std::vector<std::string> missing;
    t_col_ = require("Time (s)", missing);
    for (int a = 0; a < 3; ++a) gyr_col_[a] = require(kFusionGyr[a], missing);
    for (int a = 0; a < 3; ++a) acc_col_[a] = require(kFusionAcc[a], missing);
    if (!missing.empty())
        throw csv_.error(1, "Fusion format: missing required column(s): " + join(missing));
    std::vector<std::string> mag_missing;
    for (int a = 0; a < 3; ++a) mag_col_[a] = require(kFusionMag[a], mag_missing);
    if (mag_missing.size() != 0 && mag_missing.size() != 3)
        throw csv_.error(1,
                         "Fusion format: magnetometer columns come as all three or none; "
                         "missing: " +
                             join(mag_missing));
    has_mag_ = mag_missing.empty();
    gyr_scale_ = kDegToRad;
    acc_scale_ = kStandardGravity;
}

bool ImuLogReader::next(Sample& s) {
    bool got = false;
    try {
        got = read_row(s);
    } catch (const LogError& e) {
        if (rejected_++ == 0) first_rejected_ = e.what();
        throw;
    }
    if (got || rows_ > 0) return got;
    // Report the line after the last one read: that is where a row was expected.
    std::string why = "no data rows after the header";
    if (rejected_ > 0)
        why = "no valid data rows after the header (" + std::to_string(rejected_) +
              " rejected; the first: " + first_rejected_ + ")";
    throw LogError(csv_.source_name() + ":" + std::to_string(csv_.line() + 1) + ":1: " + why);
}

bool ImuLogReader::read_row(Sample& s) {
    if (!csv_.next(row_)) return false;
    const double t = row_[t_col_];
    // 9.2e9 s keeps t*1e9 inside int64 ns.
    if (!std::isfinite(t) || std::fabs(t) > 9.2e9)
        throw csv_.error(csv_.field_col(t_col_),
                         "time stamp must be a finite number of seconds in column " +
                             quote(csv_.columns()[t_col_]));
    if (rows_ > 0 && t < last_t_) {
        char a[32], b[32];
        *std::to_chars(a, a + sizeof a - 1, t).ptr = '\0';
        *std::to_chars(b, b + sizeof b - 1, last_t_).ptr = '\0';
        throw csv_.error(csv_.field_col(t_col_),
                         std::string("time goes backwards: ") + a + " s after " + b + " s");
    }
    last_t_ = t;

    s = Sample{};
    s.seq = rows_++;
    s.t_ns = std::llround(t * 1e9);
    auto group = [&](const std::size_t(&cols)[3], double scale, Vec3d& v) {
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
            v[a] = row_[cols[a]] * scale;
            ok = ok && std::isfinite(v[a]);
        }
        return ok;
    };
    if (group(gyr_col_, gyr_scale_, s.gyr)) s.valid |= kHasGyr;
    if (group(acc_col_, acc_scale_, s.acc)) s.valid |= kHasAcc;
    if (has_mag_ && group(mag_col_, 1.0, s.mag)) s.valid |= kHasMag;
    if (has_temp_) {
        s.temp_c = row_[temp_col_];
        if (std::isfinite(s.temp_c)) s.valid |= kHasTemp;
    }
    return true;
}

// ---------------------------------------------------------------------------------------------
// ImuLogWriter

ImuLogWriter::ImuLogWriter(std::ostream& out, bool with_temp, bool with_time, bool with_seq)
    : out_(out), with_temp_(with_temp), with_time_(with_time), with_seq_(with_seq) {
    out_ << "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,"
            "mag_x_uT,mag_y_uT,mag_z_uT"
         << (with_temp_ ? ",temp_c" : "") << (with_seq_ ? ",seq" : "")
         << (with_time_ ? ",time\n" : "\n");
}

namespace {
// An ISO 8601 time as the protocol writes it, short enough for the row buffer.
bool is_iso_time_text(std::string_view t) {
    return t.size() <= 40 && t.find_first_not_of("0123456789-:.TZ") == std::string_view::npos;
}
}  // namespace

void ImuLogWriter::write(const Sample& s, std::string_view time) {
    char buf[512];
    char* p = buf;
    char* const end = buf + sizeof buf;
    // t_s from integer ns: exact, no binary rounding in the file.
    const std::uint64_t mag_ns =
        s.t_ns < 0 ? 0 - static_cast<std::uint64_t>(s.t_ns) : static_cast<std::uint64_t>(s.t_ns);
    if (s.t_ns < 0) *p++ = '-';
    p = std::to_chars(p, end, mag_ns / 1000000000u).ptr;
    *p++ = '.';
    char frac[16];
    char* fe = std::to_chars(frac, frac + sizeof frac, mag_ns % 1000000000u).ptr;
    const auto digits = static_cast<std::size_t>(fe - frac);
    for (std::size_t i = digits; i < 9; ++i) *p++ = '0';
    p = std::copy(frac, fe, p);

    auto number = [&](double v, bool valid) {
        *p++ = ',';
        if (!valid || std::isnan(v)) {
            p = std::copy_n("nan", 3, p);
        } else {
            p = std::to_chars(p, end, v).ptr;
        }
    };
    for (double v : s.gyr) number(v, s.has(kHasGyr));
    for (double v : s.acc) number(v, s.has(kHasAcc));
    for (double v : s.mag) number(v, s.has(kHasMag));
    if (with_temp_) number(s.temp_c, s.has(kHasTemp));
    if (with_seq_) {
        *p++ = ',';
        p = std::to_chars(p, end, s.seq).ptr;
    }
    if (with_time_) {
        *p++ = ',';
        if (is_iso_time_text(time)) p = std::copy(time.begin(), time.end(), p);
    }
    *p++ = '\n';
    out_.write(buf, p - buf);
}

}  // namespace imud
