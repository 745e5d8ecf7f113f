#include "daemon/capture_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>
#include <vector>

#include "devices/log_csv.hpp"
#include "ipc/iso_time.hpp"

namespace imud {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void capture_fail_errno(int err, const std::string& what) {
    throw std::system_error(err, std::generic_category(), what);
}

// "NAME-YYYYmmddTHHMMSS-NNNN.csv" (or .csv.gz) → NNNN, or -1 for any other name.
long long capture_counter_of(std::string file, const std::string& stem) {
    if (file.ends_with(".csv.gz")) file.resize(file.size() - 3);
    const std::string prefix = stem + "-";
    if (file.size() < prefix.size() + 21 || file.compare(0, prefix.size(), prefix) != 0 ||
        file[prefix.size() + 15] != '-' || !file.ends_with(".csv"))
        return -1;
    const std::string rest = file.substr(prefix.size() + 16, file.size() - prefix.size() - 20);
    if (rest.empty() || rest.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stoll(rest.substr(0, 15));
}

// Compresses `path` to `path`.gz (written as .gz.tmp, synced, renamed), then removes `path`.
// On failure the plain file stays and the reason is returned.
std::string capture_gzip_file(const std::string& path) {
    const std::string gz = path + ".gz", tmp = gz + ".tmp";
    const int in = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (in < 0) return "cannot read " + path + ": " + std::strerror(errno);
    const int out =
        ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
    const int zfd = out >= 0 ? ::dup(out) : -1;
    gzFile z = zfd >= 0 ? gzdopen(zfd, "wb1") : nullptr;  // level 1: cheap, still ~3x
    std::string why;
    if (!z) why = "cannot create " + tmp + ": " + std::strerror(errno ? errno : ENOMEM);
    char buf[1 << 16];
    for (ssize_t n; why.empty() && (n = ::read(in, buf, sizeof buf)) != 0;) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 || gzwrite(z, buf, static_cast<unsigned>(n)) != n)
            why = "cannot compress " + path + " to " + gz;
    }
    if (z && gzclose(z) != Z_OK && why.empty()) why = "cannot write " + gz;
    if (z == nullptr && zfd >= 0) ::close(zfd);
    if (why.empty() && ::fsync(out) != 0) why = "cannot write " + gz + ": " + std::strerror(errno);
    if (out >= 0) ::close(out);
    ::close(in);
    if (why.empty() && ::rename(tmp.c_str(), gz.c_str()) != 0)
        why = "cannot rename " + tmp + ": " + std::strerror(errno);
    if (!why.empty()) {
        ::unlink(tmp.c_str());
        return why;
    }
    // The rename on the disk before the plain file goes: a power cut leaves one of the two.
    const int dir =
        ::open(fs::path(path).parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        ::fsync(dir);
        ::close(dir);
    }
    ::unlink(path.c_str());
    return {};
}

}  // namespace

void CaptureFiles::rotate() {
    close();
    if (!gzip_ || path_.empty()) return;
    std::string why = capture_gzip_file(path_);
    if (why.empty())
        path_ += ".gz";
    else
        compress_error_ = std::move(why);
}

std::string CaptureFiles::safe_name(const std::string& device) {
    std::string out = device.empty() ? "device" : device;
    for (char& c : out) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
        if (!ok) c = '_';
    }
    if (out == "." || out == "..") out = "_";
    return out;
}

CaptureFiles::CaptureFiles(std::string dir, const std::string& device, std::uint64_t max_bytes,
                           std::size_t max_files, bool gzip)
    : stem_(safe_name(device)), max_bytes_(max_bytes), max_files_(max_files), gzip_(gzip) {
    folder_ = (fs::path(std::move(dir)) / stem_).string();
    writer_ = std::make_unique<ImuLogWriter>(row_, true, true, true);
    header_ = row_.str();
    row_.str("");
}

CaptureFiles::~CaptureFiles() { close(); }

void CaptureFiles::close() {
    if (fd_ < 0) return;
    ::fsync(fd_);  // a closed file is complete on the disk
    ::close(fd_);
    fd_ = -1;
    dirty_ = false;
}

std::string CaptureFiles::next_path() {
    if (!counter_known_) {  // go on after the files already there (a restart)
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(folder_, ec)) {
            const long long n = capture_counter_of(e.path().filename().string(), stem_);
            if (n >= 0)
                counter_ = std::max<std::uint64_t>(counter_, static_cast<std::uint64_t>(n) + 1);
        }
        counter_known_ = true;
    }
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    ::gmtime_r(&now, &tm);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", &tm);
    char number[24];
    std::snprintf(number, sizeof number, "%04llu", static_cast<unsigned long long>(counter_++));
    return folder_ + "/" + stem_ + "-" + stamp + "-" + number + ".csv";
}

void CaptureFiles::open_next() {
    std::error_code ec;
    fs::create_directories(folder_, ec);
    if (ec) capture_fail_errno(ec.value(), "cannot create " + folder_);
    // O_EXCL: never append to (or block on) whatever sits at the name; take the next one.
    std::string path;
    int fd = -1;
    for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
        path = next_path();
        fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (fd < 0 && errno != EEXIST) capture_fail_errno(errno, "cannot create " + path);
    }
    if (fd < 0) capture_fail_errno(EEXIST, "cannot create " + path);
    fd_ = fd;
    path_ = path;
    bytes_ = 0;
    try {
        write_all(header_);
    } catch (...) {
        ::close(fd_);
        fd_ = -1;
        ::unlink(path.c_str());  // an empty file would only be noise
        throw;
    }
    ++opened_;
    remove_oldest();
}

void CaptureFiles::remove_oldest() {
    if (max_files_ == 0) return;
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder_, ec))
        if (capture_counter_of(e.path().filename().string(), stem_) >= 0)
            names.push_back(e.path().string());
    std::sort(names.begin(), names.end());  // the names sort in time order
    for (std::size_t i = 0; i + max_files_ < names.size(); ++i)
        if (names[i] != path_) fs::remove(names[i], ec);
}

void CaptureFiles::write_all(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        const int err = n < 0 ? errno : ENOSPC;
        // Leave only whole lines behind: cut off what this call wrote of the text.
        if (done > 0 && ::ftruncate(fd_, static_cast<off_t>(bytes_)) == 0)
            ::lseek(fd_, static_cast<off_t>(bytes_), SEEK_SET);
        capture_fail_errno(err, "cannot write " + path_);
    }
    bytes_ += text.size();
    dirty_ = true;
}

std::size_t CaptureFiles::write(std::span<const CaptureRecord> records, std::string& error) {
    std::size_t done = 0;
    try {
        while (done < records.size()) {
            if (fd_ < 0) open_next();
            // Rows up to the size limit (at least one per file), then one write(2).
            batch_.clear();
            std::size_t n = 0;
            while (done + n < records.size()) {
                const CaptureRecord& r = records[done + n];
                time_.clear();
                if (r.realtime_ns != 0) ipc::append_iso8601(time_, r.realtime_ns, 6, true);
                row_.str("");
                writer_->write(r.sample, time_);
                const std::string row = row_.str();
                const bool first = bytes_ == header_.size() && batch_.empty();
                if (!first && bytes_ + batch_.size() + row.size() > max_bytes_) break;
                batch_ += row;
                ++n;
            }
            if (!batch_.empty()) write_all(batch_);
            done += n;
            records_ += n;
            if (done < records.size()) rotate();  // full: the next row opens a new file
        }
    } catch (const std::exception& e) {
        error = e.what();
        close();
    }
    return done;
}

void CaptureFiles::sync(std::int64_t now_ns, std::int64_t every_ns) {
    if (fd_ < 0 || !dirty_ || now_ns - last_sync_ns_ < every_ns) return;
    ::fdatasync(fd_);
    dirty_ = false;
    last_sync_ns_ = now_ns;
}

}  // namespace imud
