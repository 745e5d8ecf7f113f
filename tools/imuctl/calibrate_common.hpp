// Shared by the `imuctl calibrate` subcommands: long requests, the progress bar, whether a
// human is at the terminal.
#pragma once

#include <chrono>
#include <string>

#include <nlohmann/json.hpp>

#include "ipc/client.hpp"
#include "tools/imuctl/commands.hpp"

namespace imuctl {

/// Like ask(), with a timeout long enough for a collection of `seconds`.
nlohmann::json ask_long(imud::ipc::Client& c, const std::string& request,
                        const std::string& expect_class, double seconds);
/// "\r[#####.....]  50 %  note" on stderr when it is a terminal; nothing otherwise.
void progress(double fraction, const std::string& note);
void progress_done();
/// stdin is a terminal and --yes was not given: wait for Enter between poses.
bool interactive(bool yes);
/// "x, y, z" with `decimals`.
std::string vec_text(const nlohmann::json& v, int decimals);

void register_calibrate_gyro(CLI::App& parent, GlobalOptions& g);
void register_calibrate_accel(CLI::App& parent, GlobalOptions& g);
void register_calibrate_mag_live(CLI::App& parent, GlobalOptions& g);

}  // namespace imuctl
