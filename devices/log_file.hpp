// Opening an IMU log for reading: a plain file, or a gzip-compressed one (name ending in ".gz",
// as imud's capture leaves its closed files with [capture] compress = "gzip"), through zlib.
#pragma once

#include <istream>
#include <memory>
#include <string>

namespace imud {

/// Opens `path` for binary reading; ".gz" names are decompressed on the fly. Throws
/// std::system_error (errno and the path) when it cannot be opened. A damaged compressed
/// stream ends early: the reader then sees a torn last line, or fewer rows.
std::unique_ptr<std::istream> open_log_file(const std::string& path);

/// True for names that open_log_file decompresses.
bool is_gzip_name(const std::string& path);

}  // namespace imud
