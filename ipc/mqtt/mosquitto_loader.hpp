// libmosquitto is loaded when the MQTT output starts, not when imud starts: it pulls in
// OpenSSL, 1.7 MB of resident memory in every imud that has no [mqtt] (the issue-14 budget is
// 8 MiB), as systemd loads its optional libraries. mosquitto_loader.cpp defines the mosquitto_*
// functions the output calls; the first, mosquitto_lib_init, opens libmosquitto.so.1 and
// resolves them all.
#pragma once

namespace imud::ipc {

/// Why libmosquitto could not be loaded ("" once it is loaded, or before the first try).
const char* mosquitto_load_error();

}  // namespace imud::ipc
