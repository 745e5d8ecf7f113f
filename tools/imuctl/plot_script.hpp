// The Python plot scripts imuctl runs (tools/paper_plots.py, tools/allan_plot.py): where to
// find one, and running it with /usr/bin/python3.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace imuctl {

/// `given` (--plot-script) if set, else $`env`, else tools/`file` in the working directory or
/// next to a build tree above the running imuctl, else <prefix>/share/imud/`file`. Throws
/// Failure (kInputError) naming `file` when none exists.
std::filesystem::path find_plot_script(const std::string& given, const char* env, const char* file);

/// Runs /usr/bin/python3 `script` `args`... (fork/exec, not system(): no shell quoting of user
/// paths) and waits; throws Failure (kInputError) when it cannot start or exits non-zero.
void run_plot_script(const std::filesystem::path& script, const std::vector<std::string>& args);

}  // namespace imuctl
