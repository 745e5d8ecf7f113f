// Answers the requests the ipc server hands to the daemon: DEVICES, POLL, BIAS, GET, SET,
// RESET, ADD, REMOVE (CALIBRATE and CALIBRATION: daemon/calibration_requests). Runs on the server
// thread (ADD's open on the DeviceOpener's); argument errors become ERROR replies.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "daemon/calibration_requests.hpp"
#include "daemon/capture.hpp"
#include "daemon/device_manager.hpp"
#include "daemon/device_opener.hpp"
#include "daemon/outputs.hpp"
#include "ipc/server.hpp"

namespace imud {

class RequestHandler : public ipc::Handler {
public:
    /// `estimator_defaults` are the config's [estimator] values, applied to devices added by ADD.
    /// `outputs` (may be null) are listed in DEVICES.
    RequestHandler(DeviceManager& devices, DeviceOpener& opener,
                   std::function<std::map<std::string, std::string>()> estimator_defaults,
                   const Outputs* outputs = nullptr);

    /// Every request but ADD, answered at once on the server thread.
    std::vector<std::string> handle(const ipc::Request& r, const ipc::Peer& p) override;
    /// ADD: checked here, opened on the opener's thread, answered through `reply`.
    bool handle_later(const ipc::Request& r, const ipc::Peer& p, ipc::Reply reply) override;
    std::optional<double> device_rate(const std::string& device) override;
    std::string devices_line() override;
    /// Ends ?CALIBRATE collections in progress and the calibration worker (at shutdown,
    /// while the server still delivers their replies).
    void stop_calibration() { calibration_.stop(); }
    /// ?CAPTURE's recorder (daemon/capture_request.hpp); without one ?CAPTURE is refused.
    void set_capture(Capture* c) { capture_ = c; }

private:
    std::vector<std::string> poll(const ipc::Request& r);
    std::vector<std::string> bias(const ipc::Request& r);
    std::vector<std::string> get(const ipc::Request& r);
    std::vector<std::string> set(const ipc::Request& r);
    std::vector<std::string> reset(const ipc::Request& r);
    DeviceConfig add_config(const ipc::Request& r);
    void add(const DeviceConfig& cfg, const ipc::Reply& reply);
    void refuse_if_open(const std::string& uri);
    std::vector<std::string> remove(const ipc::Request& r);

    DeviceManager& devices_;
    DeviceOpener& opener_;
    std::function<std::map<std::string, std::string>()> estimator_defaults_;
    const Outputs* outputs_;
    CalibrationRequests calibration_{devices_};  // ?CALIBRATE, ?CALIBRATION
    Capture* capture_ = nullptr;
};

}  // namespace imud
