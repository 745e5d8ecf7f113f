// gpsd's protocol (gpsd_json(5), as gpsd 3.22 and its clients speak it) for the gpsd-compatible
// listener: VERSION with proto_major 3, gpsd's WATCH flags accepted and echoed, ATT objects
// with gpsd's field names and units, every line ending in CR LF.
#pragma once

#include <string>

#include "ipc/dialect.hpp"

namespace imud::ipc::gpsd {

/// gpsd 3.22's protocol revision, which its clients check.
inline constexpr int kProtoMajor = 3;
inline constexpr int kProtoMinor = 14;

class GpsdDialect final : public Dialect {
public:
    /// `default_rate_hz`: ATT objects per second and device when WATCH gives no "rate".
    explicit GpsdDialect(double default_rate_hz) : default_rate_hz_(default_rate_hz) {}

    std::string version() const override;
    std::string error(std::string_view message) const override;
    std::string overflow(std::string_view device, std::uint64_t lost) const override;
    std::variant<WatchSpec, std::string> watch(
        const nlohmann::json& args, const WatchSpec& current,
        const std::function<bool(const std::string&)>& device_known) const override;
    std::string watch_reply(const WatchSpec& w, const std::string& devices_line) const override;
    void encode(std::string& out, const SampleReport& r, Stream s) const override;
    bool semicolon_ends_request() const override { return true; }
    bool forwards_events() const override { return false; }

private:
    double default_rate_hz_;
};

/// One object as a gpsd line: compact JSON in the object's own order and CR LF (python3-gps
/// unpacks only lines that end in "}\r\n").
std::string gpsd_line(const nlohmann::ordered_json& j);
/// ISO 8601 UTC with milliseconds and 'Z' ("2026-12-17T09:14:05.883Z") of CLOCK_REALTIME ns:
/// gpsd's precision (libgps reads more digits, but gpsd itself writes three).
std::string iso8601_utc(std::int64_t realtime_ns);
/// The ATT object of one sample; its "time" is the sample's r.realtime_ns (none while 0).
nlohmann::ordered_json att_object(const SampleReport& r);

}  // namespace imud::ipc::gpsd
