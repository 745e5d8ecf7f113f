// imuctl record: write a device's raw samples (and their wall-clock time) to a CSV log that
// replay: and process read back.
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>

#include "devices/log_csv.hpp"
#include "tools/imuctl/online.hpp"

namespace imuctl {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// The protocol's IMU object (deg/s at the edge) back into an SI sample.
imud::Sample sample_from(const nlohmann::json& j) {
    imud::Sample s;
    s.seq = j.value("seq", std::uint64_t{0});
    s.t_ns = j.value("t_ns", std::int64_t{0});
    auto vec = [&](const char* prefix, double scale, imud::Vec3d& out) {
        const char* axes[] = {"_x", "_y", "_z"};
        for (int i = 0; i < 3; ++i) {
            std::string k = std::string(prefix) + axes[i];
            if (!j.contains(k) || !j[k].is_number()) return false;
            out[static_cast<std::size_t>(i)] = j[k].get<double>() * scale;
        }
        return true;
    };
    if (vec("gyro", kRadPerDeg, s.gyr)) s.valid |= imud::kHasGyr;
    if (vec("acc", 1.0, s.acc)) s.valid |= imud::kHasAcc;
    if (vec("mag", 1.0, s.mag)) s.valid |= imud::kHasMag;
    if (j.contains("temp") && j["temp"].is_number()) {
        s.temp_c = j["temp"].get<double>();
        s.valid |= imud::kHasTemp;
    }
    return s;
}

}  // namespace

void register_record(CLI::App& app, GlobalOptions& g) {
    struct Opts {
        std::string file, device;
        long count = 0;
        double seconds = 0;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand(
        "record", "record a device's raw samples to a CSV log (replay: reads it back)");
    cmd->add_option("file", o->file, "output CSV file ('-' = stdout)")->required();
    cmd->add_option("-d,--device", o->device, "device path (default: the only device)");
    cmd->add_option("-n,--count", o->count, "stop after N samples");
    cmd->add_option("-t,--seconds", o->seconds, "stop after this many seconds of samples");
    cmd->callback([&g, o] {
        auto c = connect(g);
        std::string dev = pick_device(*c, o->device);
        std::ofstream file;
        if (o->file != "-") {
            file.open(o->file);
            if (!file) throw Failure(kInputError, "cannot write " + o->file);
        }
        std::ostream& out = o->file == "-" ? std::cout : file;
        // The daemon's wall-clock "time" of each sample goes along (empty from one without it).
        imud::ImuLogWriter writer(out, true, true);
        ask(*c, raw_watch_request(dev), "WATCH");
        long n = 0;
        std::int64_t t0 = -1;
        std::uint64_t lost = 0;
        while (o->count == 0 || n < o->count) {
            auto j = c->read(std::chrono::milliseconds(5000));
            if (!j) continue;
            std::string cls = j->value("class", "");
            if (cls == "OVERFLOW") lost += j->value("lost", std::uint64_t{0});
            if (cls != "IMU" || j->value("kind", "") != "raw") continue;
            imud::Sample s = sample_from(*j);
            if (t0 < 0) t0 = s.t_ns;
            if (o->seconds > 0 && static_cast<double>(s.t_ns - t0) * 1e-9 > o->seconds) break;
            const auto time = j->find("time");
            writer.write(s, time != j->end() && time->is_string() ? time->get<std::string>() : "");
            ++n;
        }
        out.flush();
        if (!out) throw Failure(kInputError, "writing " + o->file + " failed");
        std::cerr << "imuctl: recorded " << n << " samples of " << dev
                  << (lost ? ", lost " + std::to_string(lost) : "") << "\n";
    });
}

}  // namespace imuctl
