#include <string>

#include <gtest/gtest.h>

#include "ipc/request.hpp"

namespace imud::ipc {
namespace {

Request ok(std::string_view line) {
    auto r = parse_request(line);
    if (auto* err = std::get_if<std::string>(&r)) {
        ADD_FAILURE() << "'" << line << "' rejected: " << *err;
        return {};
    }
    return std::get<Request>(r);
}

std::string err(std::string_view line) {
    auto r = parse_request(line);
    if (std::holds_alternative<Request>(r)) {
        ADD_FAILURE() << "'" << line << "' accepted";
        return {};
    }
    return std::get<std::string>(r);
}

TEST(ParseRequest, BareNamesWithAndWithoutSemicolon) {
    for (const char* line : {"?VERSION;", "?VERSION", "  ?VERSION;\r", "?VERSION ;"}) {
        const Request r = ok(line);
        EXPECT_EQ(r.name, "VERSION") << line;
        EXPECT_TRUE(r.args.is_object());
        EXPECT_TRUE(r.args.empty());
    }
}

TEST(ParseRequest, EveryKnownNameParses) {
    for (auto name : request_names()) {
        std::string line = "?";  // appends: GCC 12 -Wrestrict misfires on "lit" + string
        line += name;
        line += ';';
        EXPECT_EQ(ok(line).name, name);
    }
}

TEST(ParseRequest, ObjectArguments) {
    const Request r = ok(R"(?WATCH={"enable":true,"raw":false,"rate":50};)");
    EXPECT_EQ(r.name, "WATCH");
    EXPECT_EQ(r.args.at("enable"), true);
    EXPECT_EQ(r.args.at("raw"), false);
    EXPECT_EQ(r.args.at("rate"), 50);
    EXPECT_EQ(ok(R"(?WATCH={"enable":true})").args.at("enable"), true);  // ';' optional
}

TEST(ParseRequest, NestedArgumentsAreKept) {
    const Request r = ok(R"(?SET={"device":"imu0","values":{"a":[1,{"b":2.5}],"c":null}};)");
    EXPECT_EQ(r.args.at("values").at("a").at(1).at("b"), 2.5);
    EXPECT_TRUE(r.args.at("values").at("c").is_null());
}

TEST(ParseRequest, UnicodeStringsAreKept) {
    const Request r =
        ok("?SET={\"name\":\"Gr\xC3\xBC\xC3\x9F"
           "e \xE2\x9C\x93\",\"e\":\"\\u00e9\"};");
    EXPECT_EQ(r.args.at("name"),
              "Gr\xC3\xBC\xC3\x9F"
              "e \xE2\x9C\x93");
    EXPECT_EQ(r.args.at("e"), "\xC3\xA9");
}

TEST(ParseRequest, InvalidUtf8InsideJsonIsRejected) {
    EXPECT_NE(err("?SET={\"name\":\"\xFF\xFE\"};").find("bad JSON"), std::string::npos);
}

TEST(ParseRequest, NumbersStayNumbersAndStringsStayStrings) {
    const Request r = ok(R"(?WATCH={"rate":"10","decimate":3};)");
    EXPECT_TRUE(r.args.at("rate").is_string());  // meaning is checked by apply_watch
    EXPECT_TRUE(r.args.at("decimate").is_number_integer());
}

TEST(ParseRequest, GarbageIsRejectedWithAReason) {
    EXPECT_NE(err("").find("empty"), std::string::npos);
    EXPECT_NE(err("   ").find("empty"), std::string::npos);
    EXPECT_NE(err("VERSION;").find("starts with '?'"), std::string::npos);
    EXPECT_NE(err("?").find("missing request name"), std::string::npos);
    EXPECT_NE(err("?;").find("missing request name"), std::string::npos);
    EXPECT_NE(err("?version;").find("bad request name"), std::string::npos);
    EXPECT_NE(err("?V3RSION;").find("bad request name"), std::string::npos);
    EXPECT_NE(err("?\xC3\x9C"
                  "BER;")
                  .find("bad request name"),
              std::string::npos);
    EXPECT_NE(err("?FOO;").find("unknown request ?FOO"), std::string::npos);
    EXPECT_NE(err("?WATCH=").find("missing JSON object"), std::string::npos);
    EXPECT_NE(err("?WATCH={").find("bad JSON"), std::string::npos);
    EXPECT_NE(err(R"(?WATCH={"a":1} x)").find("bad JSON"), std::string::npos);
    EXPECT_NE(err("?WATCH=[1,2];").find("must be a JSON object, got array"), std::string::npos);
    EXPECT_NE(err("?WATCH=5;").find("must be a JSON object, got number"), std::string::npos);
    EXPECT_NE(err("?WATCH=\"x\";").find("got string"), std::string::npos);
    EXPECT_NE(err("?WATCH x").find("unexpected"), std::string::npos);
    EXPECT_NE(err(R"(?VERSION={"a":1};)").find("takes no arguments"), std::string::npos);
    EXPECT_NE(err(std::string("?\0\x01\x02", 4)).find("bad request name"), std::string::npos);
}

// nlohmann reports a number beyond double as out_of_range, not parse_error: it used to escape
// parse_request and abort the daemon (any client could send it).
TEST(ParseRequest, NumbersBeyondDoubleAreABadRequestNotACrash) {
    for (const char* line : {R"(?POLL={"x":1e400};)", R"(?WATCH={"rate":-1e999};)",
                             R"(?SET={"device":"a","controls":{"b":[1,2,1e309]}};)"}) {
        std::variant<Request, std::string> r;
        ASSERT_NO_THROW(r = parse_request(line)) << line;
        ASSERT_TRUE(std::holds_alternative<std::string>(r)) << line;
        EXPECT_NE(std::get<std::string>(r).find("bad JSON"), std::string::npos) << line;
    }
}

TEST(ParseRequest, ErrorsNeverEchoMuchOfTheInput) {
    const std::string junk(500, 'x');
    EXPECT_LT(err(junk).size(), 120u);
}

TEST(ParseRequest, OversizeIsRejected) {
    std::string line = R"(?SET={"pad":")" + std::string(kMaxRequestBytes, 'a') + "\"}";
    const std::string e = err(line);
    EXPECT_NE(e.find("too long"), std::string::npos) << e;
    EXPECT_NE(e.find(std::to_string(line.size())), std::string::npos) << e;
    // Exactly at the limit is fine.
    std::string at_limit = R"(?SET={"pad":")";
    at_limit += std::string(kMaxRequestBytes - at_limit.size() - 2, 'a') + "\"}";
    ASSERT_EQ(at_limit.size(), kMaxRequestBytes);
    EXPECT_EQ(ok(at_limit).args.at("pad").get<std::string>().size(), kMaxRequestBytes - 15);
}

TEST(ParseRequest, PrivilegedNames) {
    for (const char* n :
         {"SET", "RESET", "ADD", "REMOVE", "SELFTEST", "CALIBRATE", "CALIBRATION", "CAPTURE"})
        EXPECT_TRUE(is_privileged_request(n));
    for (const char* n : {"VERSION", "DEVICES", "WATCH", "POLL", "BIAS", "GET"}) {
        EXPECT_FALSE(is_privileged_request(n));
    }
}

}  // namespace
}  // namespace imud::ipc
