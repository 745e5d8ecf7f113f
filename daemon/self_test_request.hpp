// ?SELFTEST={"device":D} (privileged): the chip's own self-test, run by the device's thread
// (Device::self_test), answered later through the ipc::Reply, so the server thread never waits.
// Reply: {"class":"SELFTEST","device":D,"chip":...,"method":...,"passed":bool,"checks":[{"name",
// "value","low"[,"high"],"unit","passed"}]}; ERROR for a device without a self-test, or when
// the test could not run.
#pragma once

#include <string>

#include "daemon/device_manager.hpp"
#include "devices/self_test.hpp"
#include "ipc/request.hpp"
#include "ipc/server.hpp"

namespace imud {

/// Checks the arguments, hands the test to the device; `reply` gets one line, now (an error)
/// or from the device's thread when the test is done. Returns true (taken, for handle_later).
bool handle_self_test(DeviceManager& devices, const ipc::Request& r, const ipc::Reply& reply);

/// The SELFTEST line of a test that ran (no "high" when the limit is open).
std::string self_test_line(const std::string& device, const SelfTestResult& r);

}  // namespace imud
