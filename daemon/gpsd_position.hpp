// [position] gpsd = "HOST:PORT": a thread that reads fixes from a running gpsd (its TPV
// objects, ?WATCH json) and sets the declination from them. It reconnects every few seconds
// while gpsd is away; the last known declination stays meanwhile.
#pragma once

#include <functional>
#include <string>
#include <thread>

#include "daemon/declination.hpp"
#include "ipc/gpsd/tpv.hpp"

namespace imud {

class GpsdPosition {
public:
    /// Starts reading at once; `dec` must outlive this.
    GpsdPosition(std::string host_port, Declination& dec);
    ~GpsdPosition();  ///< stops and joins
    GpsdPosition(const GpsdPosition&) = delete;
    GpsdPosition& operator=(const GpsdPosition&) = delete;

private:
    void run();
    void read_session(int fd);
    void on_fix(const ipc::GpsFix& f);
    bool wait_stop(int timeout_ms) const;  ///< true when stopped

    std::string host_port_;
    Declination& dec_;
    int stop_fd_ = -1;
    bool have_fix_ = false;
    double logged_decl_deg_ = 0;
    std::thread thread_;
};

}  // namespace imud
