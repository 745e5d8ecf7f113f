#include "devices/replay/replay_files.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "devices/device.hpp"

namespace imud {

std::vector<std::string> replay_files(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(path, ec)) return {path};
    std::vector<std::string> out;
    fs::directory_iterator it(path, ec);
    if (ec) throw DeviceError("replay: cannot read folder '" + path + "': " + ec.message());
    for (const auto& e : it) {
        const auto name = e.path().filename().string();
        if ((name.ends_with(".csv") || name.ends_with(".csv.gz")) && e.is_regular_file(ec))
            out.push_back(e.path().string());
    }
    if (out.empty())
        throw DeviceError("replay: folder '" + path + "' holds no .csv or .csv.gz log");
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace imud
