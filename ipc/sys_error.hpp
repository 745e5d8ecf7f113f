// errno as an exception whose what() names the failed step: "connect /run/imud/imud.sock: ...".
#pragma once

#include <string>
#include <system_error>

namespace imud::ipc {

inline std::system_error sys_error(int err, const std::string& what) {
    return std::system_error(err, std::generic_category(), what);
}

}  // namespace imud::ipc
