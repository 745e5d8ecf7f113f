// One device's capture files: DIR/NAME/NAME-YYYYmmddTHHMMSS-NNNN.csv (UTC time of opening, a
// counter), IMU log rows (devices/log_csv.hpp, with seq and time), closed at max_bytes, the
// oldest removed beyond max_files. Only whole lines are ever left in a file: a failed write is
// cut back to the last complete row. Not thread-safe: the capture writer thread owns it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <utility>

#include "devices/sample.hpp"

namespace imud {

class ImuLogWriter;

/// One raw sample as captured, with its wall-clock time (ns since the epoch, 0 = unknown).
struct CaptureRecord {
    std::uint32_t device = 0;  ///< the capture's own index of the device
    Sample sample;
    std::int64_t realtime_ns = 0;
};

class CaptureFiles {
public:
    /// Nothing is opened yet. `device` is a device name; characters that are not letters,
    /// digits, '.', '_' or '-' become '_' in the folder and file names.
    /// `gzip`: each full file, once closed, is compressed to NAME-...-NNNN.csv.gz (the open
    /// file and the last one stay plain CSV, readable after a crash).
    CaptureFiles(std::string dir, const std::string& device, std::uint64_t max_bytes,
                 std::size_t max_files, bool gzip = false);
    ~CaptureFiles();
    CaptureFiles(const CaptureFiles&) = delete;
    CaptureFiles& operator=(const CaptureFiles&) = delete;

    /// Appends the records, opening and rotating files as needed. Returns how many were
    /// written; fewer than given after a failure, whose text goes to `error` (the file in use
    /// is then closed, valid up to its last whole row; the next write opens a new one).
    std::size_t write(std::span<const CaptureRecord> records, std::string& error);
    /// A compression that failed since the last call (the plain file was kept), else "".
    std::string take_compress_error() { return std::exchange(compress_error_, {}); }
    /// Hands what was written to the disk (fdatasync), at most every `every_ns`.
    void sync(std::int64_t now_ns, std::int64_t every_ns);
    /// Closes the open file (fsync first). The next write opens a new one.
    void close();

    const std::string& folder() const { return folder_; }
    const std::string& file() const { return path_; }   ///< the open or last file, "" = none
    std::uint64_t bytes() const { return bytes_; }      ///< of that file
    std::uint64_t records() const { return records_; }  ///< in total
    std::uint64_t files_opened() const { return opened_; }

    /// The folder name for `device`.
    static std::string safe_name(const std::string& device);

private:
    void open_next();  // throws std::system_error / std::runtime_error
    void rotate();     // close(), then compress the closed file when asked to
    void remove_oldest();
    void write_all(const std::string& text);  // throws; cuts a partial write back
    std::string next_path();

    std::string folder_, stem_;
    std::uint64_t max_bytes_;
    std::size_t max_files_;
    bool gzip_;
    std::string compress_error_;
    int fd_ = -1;
    std::string path_;
    std::uint64_t bytes_ = 0, records_ = 0, opened_ = 0;
    std::uint64_t counter_ = 0;  // the NNNN of the next file
    bool counter_known_ = false;
    bool dirty_ = false;  // written since the last sync
    std::int64_t last_sync_ns_ = 0;
    std::ostringstream row_;                // one formatted row
    std::unique_ptr<ImuLogWriter> writer_;  // writes into row_
    std::string header_, batch_, time_;
};

}  // namespace imud
