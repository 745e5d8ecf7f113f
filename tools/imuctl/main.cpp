// imuctl: the client of imud, and the estimator's offline front end.
#include <iostream>

#include "tools/imuctl/commands.hpp"

namespace {

int run(int argc, char** argv) {
    CLI::App app{"imuctl: query and control imud; process IMU logs offline", "imuctl"};
    app.set_version_flag("--version", std::string("imuctl ") + IMUD_VERSION);
    app.require_subcommand(1);
    app.fallthrough();

    imuctl::GlobalOptions g;
    app.add_option("-s,--socket", g.socket_path,
                   "imud socket (default: $IMUD_SOCKET, /run/imud/imud.sock as root, "
                   "else $XDG_RUNTIME_DIR/imud/imud.sock)");
    app.add_flag("-j,--json", g.json, "print JSON objects instead of tables");

    imuctl::register_devices(app, g);
    imuctl::register_watch(app, g);
    imuctl::register_get_set(app, g);
    imuctl::register_bias(app, g);
    imuctl::register_status(app, g);
    imuctl::register_record(app, g);
    imuctl::register_add_remove(app, g);
    imuctl::register_hotplug(app, g);
    imuctl::register_selftest(app, g);
    imuctl::register_calibrate(app, g);
    imuctl::register_calibration(app, g);
    imuctl::register_capture(app, g);
    imuctl::register_process(app, g);
    imuctl::register_evaluate(app, g);
    imuctl::register_calibrate_mag(app, g);
    imuctl::register_paper_table(app, g);
    imuctl::register_declination(app, g);
    imuctl::register_allan(app, g);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int rc = app.exit(e);
        return rc == 0 ? 0 : imuctl::kUsage;
    } catch (const imuctl::Failure& f) {
        std::cerr << "imuctl: " << f.what() << "\n";
        return f.code;
    } catch (const std::exception& e) {
        std::cerr << "imuctl: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

}  // namespace

// Whatever escapes (a registration error, bad_alloc) ends with a message and 1, not an abort.
int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "imuctl: " << e.what() << "\n";
    } catch (...) {
        std::cerr << "imuctl: unknown exception\n";
    }
    return 1;
}
