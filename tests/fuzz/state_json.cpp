// Fuzz target state_json: a state file's text. It goes through the daemon's own loader
// (StateStore::load, which must report a bad file and never throw) and, parsed, straight into
// est::state_from_json (which may throw only std::invalid_argument). A state it accepts must
// survive state_to_json -> state_from_json unchanged. Its "calibration" object (issue 16) goes
// through calibration_from_json the same way, and must round-trip.
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon/calibration_store.hpp"
#include "daemon/state_store.hpp"
#include "estimator/state.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {

// One directory per fuzzing process, in memory when /dev/shm exists; removed at exit.
struct Scratch {
    imud::StateStore store{[] {
        const char* base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        return std::string(base) + "/imud-fuzz-state-" + std::to_string(getpid());
    }()};
    ~Scratch() {
        std::remove(store.path_for("fuzz").c_str());
        rmdir(store.dir().c_str());
    }
};

imud::StateStore& store() {
    static Scratch s;
    return s.store;
}

void direct(const nlohmann::json& j) {
    imud::est::State s;
    try {
        s = imud::est::state_from_json(j);
    } catch (const std::invalid_argument&) {
        return;
    }
    const nlohmann::json once = imud::est::state_to_json(s);
    const imud::est::State back = imud::est::state_from_json(once);  // must not throw
    FUZZ_CHECK(imud::est::state_to_json(back) == once);
}

void calibration(const nlohmann::json& j) {
    imud::DeviceCalibration c;
    try {
        c = imud::calibration_from_json(j);
    } catch (const std::invalid_argument&) {
        return;
    }
    const nlohmann::json once = imud::calibration_to_json(c);
    FUZZ_CHECK(imud::calibration_to_json(imud::calibration_from_json(once)) == once);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = store().path_for("fuzz");
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size) std::fwrite(data, 1, size, f);
        std::fclose(f);
        std::string problem;
        const auto loaded = store().load("fuzz", &problem);
        FUZZ_CHECK(loaded.has_value() || !problem.empty());
    }
    const auto doc = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return 0;
    direct(doc);
    if (doc.is_object() && doc.contains("estimator")) direct(doc["estimator"]);
    calibration(doc);
    if (doc.is_object() && doc.contains("calibration")) calibration(doc["calibration"]);
    return 0;
}
