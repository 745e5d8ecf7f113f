#include "devices/chips/chip_driver.hpp"

#include "devices/device.hpp"

namespace imud::chips {

SelfTestResult ChipDriver::self_test() {
    throw DeviceError(model() + ": no chip self-test in imud for this chip");
}

}  // namespace imud::chips
