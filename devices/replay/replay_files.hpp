// Which files a `replay:` path plays: a log file itself, or the .csv files of a folder (one
// device's capture set, DEVICE-YYYYmmddTHHMMSS-NNNN.csv) in name order, which is time order.
#pragma once

#include <string>
#include <vector>

namespace imud {

/// `path` alone when it is not a folder (open() checks it); else the folder's regular *.csv and
/// *.csv.gz files (a capture's closed files, compressed), sorted by name. Throws DeviceError for a
/// folder that cannot be read or has none.
std::vector<std::string> replay_files(const std::string& path);

}  // namespace imud
