// ?CALIBRATE and ?CALIBRATION (privileged; imud-protocol(7)). Both are answered later, on a
// worker thread of their own: a collection lasts seconds and a stored calibration is written
// with fsync, and neither may hold up the server thread.
//   ?CALIBRATE={"device":D,"sensor":"gyro","seconds":S}   rest of S s → bias stored and applied
//   ?CALIBRATE={"device":D,"sensor":"accel"|"mag","seconds":S}   one chunk of raw data
//   ?CALIBRATION={"device":D}                       what is stored
//   ?CALIBRATION={"device":D,"accel":{..}}  /  {"mag":{..}}   store a fit made by the client
//   ?CALIBRATION={"device":D,"reset":true[,"sensor":X]}      forget it (or one sensor's)
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "daemon/calibration_collector.hpp"
#include "daemon/device_manager.hpp"
#include "daemon/device_opener.hpp"
#include "ipc/request.hpp"
#include "ipc/server.hpp"

namespace imud {

class CalibrationRequests {
public:
    explicit CalibrationRequests(DeviceManager& devices);
    ~CalibrationRequests();  ///< stop()
    /// Cancels the collections in progress (their requests get an ERROR), joins the worker;
    /// later requests are refused.
    void stop();
    CalibrationRequests(const CalibrationRequests&) = delete;
    CalibrationRequests& operator=(const CalibrationRequests&) = delete;

    /// True (and `reply` called, now or later) for ?CALIBRATE and ?CALIBRATION.
    bool handle_later(const ipc::Request& r, const ipc::Reply& reply);

private:
    std::vector<std::string> calibrate(const ipc::Request& r);
    std::vector<std::string> calibration(const ipc::Request& r);
    CollectedSamples collect(const std::string& device, double seconds, std::size_t max_mag);

    DeviceManager& devices_;
    std::mutex mu_;
    std::vector<std::weak_ptr<CalibrationCollector>> active_;
    DeviceOpener worker_{8};  // reused as a plain job thread
};

}  // namespace imud
