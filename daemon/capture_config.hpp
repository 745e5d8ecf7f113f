// The [capture] table of imud.conf (and --capture DIR): the flight recorder's settings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace imud {

struct CaptureConfig {
    std::string dir;  ///< where the files go (one folder per device); "" = no capture
    std::uint64_t max_bytes = 64ull << 20;  ///< per file [bytes]: a full file is closed
    std::size_t max_files = 20;             ///< per device; the oldest removed; 0 = no limit
    std::vector<std::string> devices;       ///< device names (as in DEVICES); empty = all
    bool gzip = false;  ///< compress each full file once closed (NAME-...-NNNN.csv.gz; zlib)

    bool enabled() const { return !dir.empty(); }
    /// True when `device` is one of `devices` (or `devices` is empty).
    bool wants(const std::string& device) const;
    bool operator==(const CaptureConfig&) const = default;

    static constexpr std::uint64_t kMinBytes = 1024;
    static constexpr std::uint64_t kMaxBytes = 1ull << 40;
};

/// --capture DIR made absolute (the daemon's working directory is the caller's). Throws
/// ConfigError for an empty one.
std::string capture_dir_argument(const std::string& dir);

/// Parses [capture]; throws ConfigError naming FILE:LINE:COL and the key.
CaptureConfig parse_capture_config(const std::string& source, const toml::node& n);

}  // namespace imud
