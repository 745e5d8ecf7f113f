// ?CAPTURE (privileged): start, stop and show the flight recorder at run time; and starting the
// configured one when imud starts.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "daemon/capture.hpp"
#include "daemon/device_opener.hpp"
#include "ipc/server.hpp"

namespace imud {

/// ?CAPTURE={"action":"start","dir":D,"devices":[...],"max_bytes":N,"max_files":N}, {"action":
/// "stop"} or {"action":"status"} (the default): one CAPTURE line (with its '\n'). Unset start
/// keys keep the configured values. Throws std::invalid_argument for a bad request and
/// std::runtime_error when the capture cannot start (both become ERROR replies).
std::string capture_request(Capture* capture, const nlohmann::json& args);

/// ?CAPTURE as the server hands it over (ipc::Handler::handle_later): status is answered at
/// once; start and stop (which wait for the writer thread, hence for the disk) run on the
/// DeviceOpener's thread, so that a stalled disk never holds up the server thread. Always
/// true (the request is taken); `reply` gets the CAPTURE line or an ERROR.
bool capture_later(Capture* capture, DeviceOpener& opener, const nlohmann::json& args,
                   const ipc::Reply& reply);

/// The CAPTURE object: whether it runs, its settings, and per device state, file, bytes,
/// records, dropped and files.
nlohmann::json capture_json(const Capture& capture);

/// At start, before imud drops privileges: remembers [capture] (the defaults of a later
/// ?CAPTURE start) and creates its folder, owned by `user` (the one imud runs as later).
void prepare_capture(Capture& capture, const CaptureConfig& cfg, const std::string& user);
/// Then, as that user, before the first sample is processed: starts [capture] when it has a
/// dir. A failure is logged and imud runs on without capture: the recorder must not keep the
/// devices from being served.
void start_configured_capture(Capture& capture, const CaptureConfig& cfg);

}  // namespace imud
