// The result of a chip's own self-test (Device::self_test, ChipDriver::self_test): one check per
// sensor axis, each a measured figure against the datasheet's pass limits. Plain data; the
// procedures live with their chip cores (devices/chips/), the request in daemon/self_test_request.
#pragma once

#include <string>
#include <vector>

namespace imud {

struct SelfTestCheck {
    std::string name;  ///< "gyro_x", "accel_z", "gyro_x_offset"
    double value = 0;  ///< the measured figure, in `unit`
    double low = 0;    ///< pass limits, inclusive, in `unit`
    double high = 0;
    std::string unit;  ///< "ratio" (response / factory response), "mg", "dps"
    bool passed = false;
};

struct SelfTestResult {
    std::string chip;    ///< model() of the chip that ran it
    std::string method;  ///< the procedure and where its limits come from, one line
    std::vector<SelfTestCheck> checks;
    /// Why the test could not run (no data, bus error, device stopped); "" when it ran.
    std::string error;

    bool passed() const {
        if (!error.empty() || checks.empty()) return false;
        for (const auto& c : checks)
            if (!c.passed) return false;
        return true;
    }
};

/// A check that passes when low <= value <= high.
inline SelfTestCheck self_test_check(std::string name, double value, double low, double high,
                                     std::string unit) {
    return {std::move(name), value, low, high, std::move(unit), value >= low && value <= high};
}

}  // namespace imud
