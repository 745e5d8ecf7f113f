// Each imuctl subcommand lives in its own file and registers itself on the CLI11 app here.
// A command's callback throws imuctl::Failure (message + exit code) on error; main() prints it.
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace imuctl {

/// Exit codes, documented in imuctl(1).
enum Exit : int {
    kOk = 0,
    kUsage = 2,        ///< bad arguments (CLI11 uses 105-ish internally; we map to 2)
    kInputError = 3,   ///< a file could not be read or parsed
    kNoDaemon = 4,     ///< the socket could not be reached
    kRefused = 5,      ///< the daemon answered with ERROR
    kCheckFailed = 6,  ///< selftest: a check failed
};

struct Failure : std::runtime_error {
    int code;
    Failure(int c, const std::string& what) : std::runtime_error(what), code(c) {}
};

/// Options every subcommand may read (set on the top-level app).
struct GlobalOptions {
    std::string socket_path;  ///< "" = the default path (see ipc/paths.hpp)
    bool json = false;
};

// Offline commands (no daemon): estimator front end.
void register_process(CLI::App& app, GlobalOptions& g);
void register_evaluate(CLI::App& app, GlobalOptions& g);
void register_calibrate_mag(CLI::App& app, GlobalOptions& g);
void register_paper_table(CLI::App& app, GlobalOptions& g);
void register_declination(CLI::App& app, GlobalOptions& g);
void register_allan(CLI::App& app, GlobalOptions& g);

// Online commands (talk to imud over the socket).
void register_devices(CLI::App& app, GlobalOptions& g);
void register_watch(CLI::App& app, GlobalOptions& g);
void register_get_set(CLI::App& app, GlobalOptions& g);
void register_bias(CLI::App& app, GlobalOptions& g);
void register_status(CLI::App& app, GlobalOptions& g);
void register_record(CLI::App& app, GlobalOptions& g);
void register_add_remove(CLI::App& app, GlobalOptions& g);
void register_hotplug(CLI::App& app, GlobalOptions& g);
void register_selftest(CLI::App& app, GlobalOptions& g);
void register_calibrate(CLI::App& app, GlobalOptions& g);
void register_calibration(CLI::App& app, GlobalOptions& g);
void register_capture(CLI::App& app, GlobalOptions& g);

}  // namespace imuctl
