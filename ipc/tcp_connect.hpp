// A TCP connection to HOST:PORT (a gpsd to read fixes from), made without blocking for longer
// than a timeout: a connect to an address that drops SYNs would otherwise take minutes.
#pragma once

#include <string>

namespace imud::ipc {

/// Connects to `host_port` ("127.0.0.1:2947", "[::1]:2947", "gpsd.lan:2947"), trying each
/// address it resolves to for up to `timeout_ms`. Returns a non-blocking, close-on-exec socket.
/// Throws std::invalid_argument for a malformed address, std::system_error (with the reason)
/// when no address connects.
int connect_tcp(const std::string& host_port, int timeout_ms);

}  // namespace imud::ipc
