#include "daemon/position_config.hpp"

#include <stdexcept>

#include "daemon/config_values.hpp"
#include "ipc/tcp_listen.hpp"

namespace imud {

namespace cv = config_values;

PositionConfig parse_position_config(const std::string& source, const toml::node& n) {
    const toml::table* t = n.as_table();
    if (!t) cv::fail(source, n, "position", "expected a table: [position]");
    cv::check_keys(source, *t, "position.", {"lat", "lon", "height_m", "gpsd"});
    PositionConfig p;
    const toml::node* lat = t->get("lat");
    const toml::node* lon = t->get("lon");
    if (lat) p.lat_deg = cv::get_number(source, *lat, "position.lat", -90, 90);
    if (lon) p.lon_deg = cv::get_number(source, *lon, "position.lon", -180, 360);
    if (const toml::node* h = t->get("height_m"))
        p.height_m = cv::get_number(source, *h, "position.height_m", -1000, 850000);
    if ((lat != nullptr) != (lon != nullptr))
        cv::fail(source, n, "position", "give both lat and lon, or neither");
    if (const toml::node* g = t->get("gpsd")) {
        p.gpsd = cv::get_string(source, *g, "position.gpsd");
        try {
            ipc::parse_host_port(p.gpsd);
        } catch (const std::invalid_argument& err) {
            cv::fail(source, *g, "position.gpsd", "'" + p.gpsd + "': " + err.what());
        }
        if (lat) cv::fail(source, *g, "position.gpsd", "give lat/lon or gpsd, not both");
    }
    if (!lat && p.gpsd.empty())
        cv::fail(source, n, "position", "expected lat and lon, or gpsd = \"HOST:PORT\"");
    return p;
}

}  // namespace imud
