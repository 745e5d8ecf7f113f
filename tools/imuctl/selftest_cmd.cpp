// imuctl selftest [DEVICE] [--seconds N] [--out DIR]: the chip's own self-test (?SELFTEST),
// then a still capture of N seconds through a WATCH of the raw stream, judged by
// selftest_report.hpp; the Markdown report goes to DIR/report.md (with DIR/allan.png through
// tools/allan_plot.py) or to stdout. Exit code 6 when a check fails.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>

#include "tools/imuctl/online.hpp"
#include "tools/imuctl/plot_script.hpp"
#include "tools/imuctl/selftest_report.hpp"

namespace imuctl {
namespace {

namespace fs = std::filesystem;

struct SelftestOptions {
    std::string device, out, plot_script;
    double seconds = 60;
};

std::int64_t st_host_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The device's DEVICES entry.
nlohmann::json st_device_entry(imud::ipc::Client& c, const std::string& dev) {
    const nlohmann::json all = ask(c, "?DEVICES;", "DEVICES");  // named: the loop reads into it
    for (const auto& d : all["devices"])
        if (d.value("path", "") == dev) return d;
    throw Failure(kRefused, "imud has no device '" + dev + "'");
}

// A raw IMU line (deg/s at the edge) as an SI sample.
imud::Sample st_sample(const nlohmann::json& j) {
    imud::Sample s;
    s.seq = j.value("seq", std::uint64_t{0});
    s.t_ns = j.value("t_ns", std::int64_t{0});
    auto vec = [&](const char* prefix, double scale, imud::Vec3d& out) {
        for (std::size_t i = 0; i < 3; ++i) {
            const auto it = j.find(std::string(prefix) + "_" + "xyz"[i]);
            if (it == j.end() || !it->is_number()) return false;
            out[i] = it->get<double>() * scale;
        }
        return true;
    };
    if (vec("gyro", std::numbers::pi / 180.0, s.gyr)) s.valid |= imud::kHasGyr;
    if (vec("acc", 1.0, s.acc)) s.valid |= imud::kHasAcc;
    const auto t = j.find("temp");
    if (t != j.end() && t->is_number()) {
        s.temp_c = t->get<double>();
        s.valid |= imud::kHasTemp;
    }
    return s;
}

SelftestChip st_chip(imud::ipc::Client& c, const std::string& dev) {
    SelftestChip chip;
    try {
        chip.reply = c.request(request_line("SELFTEST", {{"device", dev}}), "SELFTEST",
                               std::chrono::milliseconds(20000));
    } catch (const imud::ipc::Refused& e) {
        chip.not_run = e.what();
        chip.refused = chip.not_run.find("no chip self-test") == std::string::npos;
    } catch (const std::exception& e) {
        throw Failure(kNoDaemon, std::string("?SELFTEST: ") + e.what());
    }
    return chip;
}

SelftestCapture st_capture(imud::ipc::Client& c, const std::string& dev, double seconds) {
    SelftestCapture cap;
    cap.seconds = seconds;
    ask(c, raw_watch_request(dev), "WATCH");
    const std::int64_t end = st_host_ns() + static_cast<std::int64_t>(seconds * 1e9);
    while (st_host_ns() < end) {
        auto j = c.read(std::chrono::milliseconds(500));
        if (!j) continue;
        const std::string cls = j->value("class", "");
        if (cls == "OVERFLOW") cap.lost_lines += j->value("lost", std::uint64_t{0});
        if (cls != "IMU" || j->value("kind", "") != "raw") continue;
        cap.samples.push_back(st_sample(*j));
        cap.host_ns.push_back(st_host_ns());
    }
    ask(c, request_line("WATCH", {{"enable", false}}), "WATCH");
    return cap;
}

SelftestDevice st_device(const nlohmann::json& before, const nlohmann::json& after) {
    SelftestDevice d;
    d.name = after.value("path", "");
    d.driver = after.value("driver", "");
    d.model = after.value("model", "");
    d.uri = after.value("uri", "");
    d.rate_hz = before.value("rate", 0.0);
    auto delta = [&](const char* k) {
        const auto a = after.value(k, std::uint64_t{0}), b = before.value(k, std::uint64_t{0});
        return a > b ? a - b : 0;
    };
    d.dropped = delta("dropped");
    d.rejected = delta("rejected");
    const auto b = before.value("stats", nlohmann::json::object());
    const auto a = after.value("stats", nlohmann::json::object());  // named: items() refers to it
    for (const auto& [name, v] : a.items()) {
        if (!v.is_number_unsigned() || name == "samples" || name == "reads" || name == "wakeups")
            continue;
        const auto was = b.value(name, std::uint64_t{0}), now = v.get<std::uint64_t>();
        if (now > was) d.grown[name] = now - was;
    }
    return d;
}

void st_write(const fs::path& p, const std::string& text) {
    std::ofstream f(p);
    f << text;
    f.close();
    if (!f) throw Failure(kInputError, "cannot write " + p.string());
}

void run_selftest(const SelftestOptions& o, const GlobalOptions& g) {
    auto c = connect(g);
    const std::string dev = pick_device(*c, o.device);
    const SelftestChip chip = st_chip(*c, dev);    // first: it interrupts the stream briefly
    const auto before = st_device_entry(*c, dev);  // the counters from here on
    const SelftestCapture cap = st_capture(*c, dev, o.seconds);
    const SelftestDevice d = st_device(before, st_device_entry(*c, dev));
    const SelftestFigures f = selftest_figures(cap, d.rate_hz);
    const auto lines = selftest_lines(d, chip, f);
    std::string plot, note = "no --out directory";
    if (!o.out.empty()) {
        std::error_code ec;
        fs::create_directories(o.out, ec);
        if (ec) throw Failure(kInputError, "cannot create " + o.out + ": " + ec.message());
        const fs::path dir(o.out);
        if (!f.allan.empty()) {
            st_write(dir / "allan.csv", selftest_allan_csv(f));
            try {
                run_plot_script(
                    find_plot_script(o.plot_script, "IMUD_ALLAN_PLOT", "allan_plot.py"),
                    {(dir / "allan.csv").string(), (dir / "allan.png").string(), dev + " (gyro)"});
                plot = "allan.png";
            } catch (const Failure& e) {
                note = e.what();  // the report is still worth having without the picture
            }
        }
        st_write(dir / "report.md", selftest_markdown(d, chip, cap, f, lines, plot, note));
        std::cerr << "imuctl: wrote " << (dir / "report.md").string()
                  << (plot.empty() ? "" : " and " + (dir / plot).string()) << "\n";
    } else {
        std::cout << selftest_markdown(d, chip, cap, f, lines, plot, note);
    }
    std::size_t failed = 0;
    for (const auto& l : lines) failed += l.kind == SelftestLine::fail;
    if (failed)
        throw Failure(kCheckFailed, "selftest: " + std::to_string(failed) + " check" +
                                        (failed > 1 ? "s" : "") + " failed");
}

}  // namespace

void register_selftest(CLI::App& app, GlobalOptions& g) {
    auto o = std::make_shared<SelftestOptions>();
    auto* cmd = app.add_subcommand(
        "selftest",
        "hardware check of a device: the chip's own self-test where it has one (privileged), "
        "then noise density, Allan deviation, sample-rate accuracy, dropped/rejected counts and "
        "temperature from a still capture; a Markdown report, exit code 6 when a check fails");
    cmd->add_option("device", o->device, "device path (default: the only device)");
    cmd->add_option("--seconds", o->seconds, "length of the still capture [s] (default 60)")
        ->check(CLI::Range(1.0, 86400.0));
    cmd->add_option("--out", o->out,
                    "write DIR/report.md and DIR/allan.png (default: print the report)");
    cmd->add_option("--plot-script", o->plot_script, "path of tools/allan_plot.py");
    cmd->callback([o, &g] { run_selftest(*o, g); });
}

}  // namespace imuctl
