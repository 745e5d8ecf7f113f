// lin_acc: a WATCH key that swaps the corrected IMU line for one with lin_acc_x..z, so the
// server encodes each variant once and clients that did not ask keep the short line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ipc/messages.hpp"
#include "ipc/watch.hpp"
#include "tests/ipc/test_support.hpp"

namespace imud::ipc {
namespace {

WatchSpec watch(const char* args) {
    auto r = apply_watch(nlohmann::json::parse(args), WatchSpec{});
    if (auto* e = std::get_if<std::string>(&r)) {
        ADD_FAILURE() << args << ": " << *e;
        return {};
    }
    return std::get<WatchSpec>(r);
}

TEST(LinAcc, OnlyTheVariantLineCarriesIt) {
    SampleReport r = test::sample("imu0", 4);
    r.lin_acc = {0.25, -0.5, 0.125};
    r.has_lin_acc = true;
    const auto with = nlohmann::json::parse(encode(r, Stream::corrected_lin_acc));
    EXPECT_EQ(with.at("class"), "IMU");
    EXPECT_EQ(with.at("kind"), "corrected");
    EXPECT_EQ(with.at("lin_acc_x").get<double>(), 0.25);
    EXPECT_EQ(with.at("lin_acc_y").get<double>(), -0.5);
    EXPECT_EQ(with.at("lin_acc_z").get<double>(), 0.125);
    const auto plain = nlohmann::json::parse(encode(r, Stream::corrected));
    EXPECT_FALSE(plain.contains("lin_acc_x"));
    EXPECT_FALSE(nlohmann::json::parse(encode(r, Stream::raw)).contains("lin_acc_x"));
    // The variant is the corrected line plus the three fields.
    for (const auto& [k, v] : plain.items()) EXPECT_EQ(with.at(k), v) << k;
    r.has_lin_acc = false;  // a sample without acc
    EXPECT_FALSE(nlohmann::json::parse(encode(r, Stream::corrected_lin_acc)).contains("lin_acc_x"));
}

TEST(LinAcc, WatchPicksOneCorrectedLine) {
    const WatchSpec plain = watch(R"({"enable":true})");
    EXPECT_TRUE(plain.has(Stream::corrected));
    EXPECT_FALSE(plain.has(Stream::corrected_lin_acc));
    const WatchSpec asks = watch(R"({"enable":true,"lin_acc":true})");
    EXPECT_FALSE(asks.has(Stream::corrected)) << "never both corrected lines";
    EXPECT_TRUE(asks.has(Stream::corrected_lin_acc));
    EXPECT_TRUE(wants(asks, Stream::corrected_lin_acc, "imu0", 0, 100));
    EXPECT_FALSE(wants(asks, Stream::corrected, "imu0", 0, 100));
    const WatchSpec off = watch(R"({"enable":true,"corrected":false,"lin_acc":true})");
    EXPECT_FALSE(off.has(Stream::corrected_lin_acc)) << "lin_acc rides on the corrected line";
    // The reply says what was asked, and reads back to the same spec.
    const auto j = nlohmann::json::parse(encode_watch(asks));
    EXPECT_EQ(j.at("corrected"), true);
    EXPECT_EQ(j.at("lin_acc"), true);
    EXPECT_FALSE(nlohmann::json::parse(encode_watch(plain)).contains("lin_acc"))
        << "the reply of a client that does not use it is unchanged";
    EXPECT_EQ(watch(encode_watch(asks).c_str()).stream_bits(), asks.stream_bits());
    auto bad = apply_watch(nlohmann::json::parse(R"({"lin_acc":1})"), WatchSpec{});
    ASSERT_TRUE(std::holds_alternative<std::string>(bad));
    EXPECT_NE(std::get<std::string>(bad).find("\"lin_acc\" must be true or false"),
              std::string::npos);
}

}  // namespace
}  // namespace imud::ipc
