#include "daemon/self_test_request.hpp"

#include <cmath>
#include <stdexcept>

#include "ipc/messages.hpp"

namespace imud {
namespace {

// The device the request names, or the only one there is.
std::string self_test_device(DeviceManager& devices, const ipc::Request& r) {
    for (auto it = r.args.begin(); it != r.args.end(); ++it)
        if (it.key() != "device")
            throw std::invalid_argument("?SELFTEST: unknown key \"" + it.key() + "\"");
    if (r.args.contains("device")) {
        const auto& d = r.args["device"];
        if (!d.is_string() || d.get_ref<const std::string&>().empty())
            throw std::invalid_argument("?SELFTEST: \"device\" must be a non-empty string");
        return d.get<std::string>();
    }
    const auto all = devices.list();
    if (all.size() != 1)
        throw std::invalid_argument(all.empty() ? "?SELFTEST: no devices"
                                                : "?SELFTEST needs \"device\": there are " +
                                                      std::to_string(all.size()));
    return all.front().name;
}

}  // namespace

std::string self_test_line(const std::string& device, const SelfTestResult& r) {
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : r.checks) {
        nlohmann::json j = {{"name", c.name},
                            {"value", c.value},
                            {"low", c.low},
                            {"unit", c.unit},
                            {"passed", c.passed}};
        if (std::isfinite(c.high)) j["high"] = c.high;
        checks.push_back(j);
    }
    return ipc::json_line({{"class", "SELFTEST"},
                           {"device", device},
                           {"chip", r.chip},
                           {"method", r.method},
                           {"passed", r.passed()},
                           {"checks", checks}});
}

bool handle_self_test(DeviceManager& devices, const ipc::Request& r, const ipc::Reply& reply) {
    try {
        const std::string dev = self_test_device(devices, r);
        devices.self_test(dev, [dev, reply](SelfTestResult res) {
            if (!res.error.empty())
                reply({ipc::encode_error("?SELFTEST: " + dev + ": " + res.error)});
            else
                reply({self_test_line(dev, res)});
        });
    } catch (const std::exception& e) {
        const std::string what = e.what();
        reply({ipc::encode_error(what.rfind("?SELFTEST", 0) == 0 ? what : "?SELFTEST: " + what)});
    }
    return true;
}

}  // namespace imud
