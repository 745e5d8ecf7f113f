// Shared plumbing of the commands that talk to imud: connecting, one-shot requests, choosing
// the device, and printing aligned tables.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ipc/client.hpp"
#include "tools/imuctl/commands.hpp"

namespace imuctl {

/// Connects to the daemon (throws Failure kNoDaemon with the path and the reason).
std::unique_ptr<imud::ipc::Client> connect(const GlobalOptions& g);

/// Sends one request and returns the reply of `expect_class` (ERROR → Failure kRefused).
nlohmann::json ask(imud::ipc::Client& c, const std::string& request,
                   const std::string& expect_class);

/// `wanted` if given, else the only device; Failure when there are none or several.
std::string pick_device(imud::ipc::Client& c, const std::string& wanted);

/// Builds "?NAME=" + args + ";" (or "?NAME;" for an empty object).
std::string request_line(const std::string& name,
                         const nlohmann::json& args = nlohmann::json::object());

/// ?WATCH of `device`'s raw IMU stream alone (record, selftest: what the sensor sent).
std::string raw_watch_request(const std::string& device);

/// Prints rows as left-aligned columns separated by two spaces; the first row is the header.
void print_table(const std::vector<std::vector<std::string>>& rows);

/// A JSON value as short text for tables: strings bare, numbers trimmed.
std::string cell(const nlohmann::json& v);

}  // namespace imuctl
