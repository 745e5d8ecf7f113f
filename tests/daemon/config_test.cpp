// imud.conf parsing and the state store: bad input is refused with file, line and key; a bad
// state file is reported and ignored.
#include "daemon/config.hpp"
#include "daemon/state_store.hpp"
#include "estimator/estimator.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

namespace imud {
namespace {

std::string error_of(const std::string& text) {
    try {
        parse_config(text, "imud.conf");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(Config, ParsesEveryKeyAndDeviceTables) {
    Config c = parse_config(R"(
socket = "/tmp/x.sock"
state_dir = "/tmp/st"
group = "imud"
user = ""
save_interval_s = 2.5
queue_capacity = 1024
client_buffer_kib = 64
[estimator]
method = "paper"
switch_time = 5
[[device]]
uri = "sim:?rate=100"
name = "desk"
[device.estimator]
method = "static"
[[device]]
uri = "replay:/tmp/a.csv"
)",
                            "imud.conf");
    EXPECT_EQ(c.socket_path, "/tmp/x.sock");
    EXPECT_EQ(c.state_dir, "/tmp/st");
    EXPECT_EQ(c.user, "");
    EXPECT_DOUBLE_EQ(c.save_interval_s, 2.5);
    EXPECT_EQ(c.queue_capacity, 1024u);
    EXPECT_EQ(c.estimator.at("method"), "paper");
    EXPECT_EQ(c.estimator.at("switch_time"), "5");
    ASSERT_EQ(c.devices.size(), 2u);
    EXPECT_EQ(c.devices[0].name, "desk");
    EXPECT_EQ(c.devices[0].estimator.at("method"), "static");
    EXPECT_EQ(c.devices[1].uri, "replay:/tmp/a.csv");
}

TEST(Config, ErrorsNameFileLineAndKey) {
    EXPECT_NE(error_of("socket = 3\n").find("imud.conf:1:"), std::string::npos);
    EXPECT_NE(error_of("socket = 3\n").find("'socket'"), std::string::npos);
    const std::string typo = error_of("\n\nsave_intervall_s = 3\n");
    EXPECT_NE(typo.find("imud.conf:3:"), std::string::npos) << typo;
    EXPECT_NE(typo.find("unknown key"), std::string::npos) << typo;
    EXPECT_NE(error_of("save_interval_s = -1\n").find("out of range"), std::string::npos);
    EXPECT_NE(error_of("[estimator]\nmethod = \"magic\"\n").find("estimator.method"), std::string::npos);
    EXPECT_NE(error_of("[estimator]\nnot_a_param = 1\n").find("not_a_param"), std::string::npos);
    EXPECT_NE(error_of("[[device]]\nname = \"x\"\n").find("missing 'uri'"), std::string::npos);
    EXPECT_NE(error_of("[[device]]\nuri = \"sim:\"\ncolour = 1\n").find("device[0].colour"), std::string::npos);
    EXPECT_NE(error_of("socket = \"unterminated\n").find("imud.conf:1:"), std::string::npos);
    EXPECT_NE(error_of("device = 3\n").find("[[device]]"), std::string::npos);
}

TEST(Config, UsbTable) {
    EXPECT_FALSE(parse_config("", "imud.conf").usb.hotplug);
    Config c = parse_config("[usb]\nhotplug = true\nids = [\"1209:0001\", \"054C:0ce6, 0403:6001\"]\n",
                            "imud.conf");
    EXPECT_TRUE(c.usb.hotplug);
    EXPECT_EQ(c.usb.ids, (std::vector<usb::UsbId>{{0x1209, 0x0001}, {0x054c, 0x0ce6}, {0x0403, 0x6001}}));
    EXPECT_EQ(parse_config("[usb]\nids = \"1209:0001\"\n", "imud.conf").usb.ids.size(), 1u);

    const std::string bad_id = error_of("[usb]\n\nids = [\"1209:0001\", \"12g9:1\"]\n");
    EXPECT_NE(bad_id.find("imud.conf:3:"), std::string::npos) << bad_id;
    EXPECT_NE(bad_id.find("usb.ids"), std::string::npos) << bad_id;
    EXPECT_NE(bad_id.find("12g9:1"), std::string::npos) << bad_id;
    EXPECT_NE(error_of("[usb]\nids = [3]\n").find("expected a string"), std::string::npos);
    EXPECT_NE(error_of("[usb]\nhotplug = \"yes\"\n").find("usb.hotplug"), std::string::npos);
    EXPECT_NE(error_of("[usb]\nhotplugs = true\n").find("unknown key"), std::string::npos);
    EXPECT_NE(error_of("usb = 1\n").find("[usb]"), std::string::npos);
}

TEST(Config, MissingFileIsAnErrorOnlyWhenRequired) {
    EXPECT_NO_THROW(load_config("/nonexistent/imud.conf", false));
    EXPECT_THROW(load_config("/nonexistent/imud.conf", true), ConfigError);
}

class StateStoreTest : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/imud-store-XXXXXX";
        dir_ = mkdtemp(tmpl);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string dir_;
};

TEST_F(StateStoreTest, SavesAtomicallyAndRestoresTheSameState) {
    StateStore store(dir_ + "/sub/dir");
    est::Estimator e;
    est::Input in;
    in.dt = 0.01;
    in.gyr = {0.01, -0.02, 0.03};
    in.acc = {0, 0, 9.81};
    for (int i = 0; i < 500; ++i) e.update(in);
    store.save("serial-/dev/ttyUSB0-vectornav", e.state(), "hybrid");
    EXPECT_FALSE(std::filesystem::exists(store.path_for("serial-/dev/ttyUSB0-vectornav") + ".tmp"));
    std::string problem;
    auto back = store.load("serial-/dev/ttyUSB0-vectornav", &problem);
    ASSERT_TRUE(back) << problem;
    est::Estimator restored;
    restored.set_state(*back);
    EXPECT_EQ(restored.update(in).bias, e.update(in).bias);
}

TEST_F(StateStoreTest, CorruptForeignAndMissingFilesAreReportedNotFatal) {
    StateStore store(dir_);
    std::string problem;
    EXPECT_FALSE(store.load("nothing-here", &problem));
    EXPECT_TRUE(problem.empty());
    std::ofstream(store.path_for("torn")) << "{\"format\": \"imud-estimator-state\", \"vers";
    EXPECT_FALSE(store.load("torn", &problem));
    EXPECT_NE(problem.find("ignored"), std::string::npos);
    est::Estimator e;
    store.save("device-a", e.state(), "hybrid");
    std::filesystem::copy_file(store.path_for("device-a"), store.path_for("device-b"));
    problem.clear();
    EXPECT_FALSE(store.load("device-b", &problem));
    EXPECT_NE(problem.find("belongs to device 'device-a'"), std::string::npos) << problem;
    std::ofstream(store.path_for("typed")) << R"({"format": 7, "version": "1"})";
    problem.clear();
    EXPECT_FALSE(store.load("typed", &problem));
    EXPECT_FALSE(problem.empty());
}

}  // namespace
}  // namespace imud
