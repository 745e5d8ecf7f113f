#include "tools/imuctl/offline_io.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iostream>
#include <system_error>

#include "devices/log_file.hpp"
#include "devices/text.hpp"

namespace imuctl {

InputFile::InputFile(const std::string& path) : in_(&std::cin), name_(path) {
    if (path == "-") {
        name_ = "<stdin>";
        return;
    }
    // Binary: the CSV reader handles CRLF itself and reports byte columns. A .gz name (a
    // capture's closed file) is read through zlib.
    try {
        file_ = imud::open_log_file(path);
    } catch (const std::system_error& e) {
        throw Failure(kInputError, "cannot open " + path + ": " + std::strerror(e.code().value()));
    }
    in_ = file_.get();
}

OutputFile::OutputFile(const std::string& path) : out_(&std::cout), name_(path) {
    if (path == "-") {
        name_ = "<stdout>";
        return;
    }
    file_.open(path, std::ios::binary | std::ios::trunc);
    if (!file_) throw Failure(kInputError, "cannot write " + path + ": " + std::strerror(errno));
    out_ = &file_;
}

void OutputFile::finish() {
    out_->flush();
    if (file_.is_open()) file_.close();
    if (!*out_ || (out_ == &file_ && file_.fail()))
        throw Failure(kInputError, "error writing " + name_);
}

ImuLog read_imu_log(const std::string& path) {
    InputFile in(path);
    ImuLog log;
    log.name = in.name();
    try {
        imud::ImuLogReader reader(in.stream(), in.name());
        log.format = reader.format();
        log.has_mag = reader.has_mag_columns();
        imud::Sample s;
        while (reader.next(s)) log.samples.push_back(s);
        report_torn_line(reader);
    } catch (const imud::LogError& e) {
        throw Failure(kInputError, e.what());
    }
    if (in.stream().bad()) throw Failure(kInputError, "error reading " + in.name());
    return log;
}

// A log cut off by a crash (imud's capture): the rows before it are good.
void report_torn_line(const imud::ImuLogReader& reader) {
    if (!reader.torn_last_line().empty())
        std::cerr << "imuctl: skipped torn last line: " << reader.torn_last_line() << "\n";
}

std::size_t CsvTable::index(std::string_view n) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == n) return i;
    throw Failure(kInputError, name + ": no column '" + std::string(n) + "'");
}

const std::vector<double>& CsvTable::col(std::string_view n) const { return data[index(n)]; }

Failure CsvTable::error_at(std::size_t row, std::string_view column,
                           const std::string& what) const {
    // The byte column is not kept per row; name the CSV column instead (always col 1).
    return Failure(kInputError, name + ":" + std::to_string(row < lines.size() ? lines[row] : 1) +
                                    ":1: column '" + std::string(column) + "': " + what);
}

CsvTable read_csv_table(const std::string& path, const std::vector<std::string>& required,
                        bool all_columns) {
    InputFile in(path);
    CsvTable t;
    t.name = in.name();
    try {
        imud::CsvReader reader(in.stream(), in.name());
        t.columns = reader.columns();
        std::vector<std::string> missing;
        std::vector<bool> wanted(t.columns.size(), all_columns);
        for (const auto& r : required) {
            if (auto c = reader.column(r)) {
                wanted[*c] = true;
            } else {
                missing.push_back(r);
            }
        }
        if (!missing.empty())
            throw reader.error(1, "missing required column(s): " + imud::join(missing));
        reader.parse_only(wanted);
        t.data.resize(t.columns.size());
        std::vector<double> row;
        while (reader.next(row)) {
            for (std::size_t c = 0; c < row.size(); ++c)
                if (wanted[c]) t.data[c].push_back(row[c]);
            t.lines.push_back(reader.line());
        }
    } catch (const imud::LogError& e) {
        throw Failure(kInputError, e.what());
    }
    if (in.stream().bad()) throw Failure(kInputError, "error reading " + in.name());
    return t;
}

double median_dt_s(const std::vector<imud::Sample>& samples) {
    std::vector<std::int64_t> dts;
    dts.reserve(samples.size());
    for (std::size_t i = 1; i < samples.size(); ++i) {
        const std::int64_t d = samples[i].t_ns - samples[i - 1].t_ns;
        if (d > 0) dts.push_back(d);
    }
    if (dts.empty()) return 0;
    auto mid = dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2);
    std::nth_element(dts.begin(), mid, dts.end());
    return static_cast<double>(*mid) * 1e-9;
}

void append_number(std::string& out, double v) {
    if (std::isnan(v)) {
        out += "nan";
        return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void append_seconds(std::string& out, std::int64_t t_ns) {
    const std::uint64_t mag =
        t_ns < 0 ? 0 - static_cast<std::uint64_t>(t_ns) : static_cast<std::uint64_t>(t_ns);
    if (t_ns < 0) out += '-';
    char buf[24];
    out.append(buf, std::to_chars(buf, buf + sizeof buf, mag / 1000000000u).ptr);
    std::uint64_t frac = mag % 1000000000u;
    out += '.';
    if (frac == 0) {
        out += '0';
        return;
    }
    int digits = 9;
    while (frac % 10 == 0) {
        frac /= 10;
        --digits;
    }
    char* e = std::to_chars(buf, buf + sizeof buf, frac).ptr;
    out.append(static_cast<std::size_t>(digits - (e - buf)), '0');
    out.append(buf, e);
}

std::int64_t seconds_to_ns(double t_s) { return std::llround(t_s * 1e9); }

}  // namespace imuctl
