#include "json/json_input.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

using nlohmann::json;

std::string error_of(const std::string& text) {
    try {
        parse_json_input(text, "thing");
    } catch (const std::invalid_argument& e) {
        return e.what();
    } catch (const json::exception& e) {
        return "json: " + json_error_reason(e);
    }
    return "(no error)";
}

std::string nested(int levels) { return std::string(levels, '[') + std::string(levels, ']'); }

TEST(ParseJsonInput, AcceptsSixtyFourLevelsAndNoMore) {
    EXPECT_EQ(parse_json_input(nested(64), "thing").dump().size(), 128u);
    EXPECT_EQ(error_of(nested(65)), "thing: arrays and objects nest deeper than 64 levels");
    // Objects count as levels as arrays do, in any mix.
    std::string mixed;
    for (int i = 0; i < 65; ++i) mixed += i % 2 ? "[" : "{\"k\":";
    EXPECT_EQ(error_of(mixed), "thing: arrays and objects nest deeper than 64 levels");
}

TEST(ParseJsonInput, StopsAHundredThousandLevelsAtTheBound) {
    // What would overflow the stack of anything recursive over the value.
    EXPECT_EQ(error_of(std::string(100000, '[')), "thing: arrays and objects nest deeper than 64 levels");
    EXPECT_EQ(error_of("{\"a\":" + nested(100000) + "}"), "thing: arrays and objects nest deeper than 64 levels");
}

TEST(ParseJsonInput, RejectsAKeyGivenTwiceAtAnyLevel) {
    EXPECT_EQ(error_of(R"({"a": 1, "a": 2})"), "thing: the key 'a' is given twice in one object");
    EXPECT_EQ(error_of(R"({"a": {"b": 1, "c": 2, "b": 3}})"), "thing: the key 'b' is given twice in one object");
    // The same key in different objects is fine.
    EXPECT_EQ(parse_json_input(R"({"a": {"a": 1}, "b": [{"a": 1}, {"a": 2}]})", "thing")["b"][1]["a"], 2);
}

TEST(ParseJsonInput, RejectsANulByte) {
    EXPECT_EQ(error_of(std::string("{}\0{\"a\": 1}", 11)),
              "thing: a NUL byte at byte 2 (JSON text has none, and the parser would stop there)");
    EXPECT_EQ(error_of(std::string("\0", 1)).rfind("thing: a NUL byte at byte 0", 0), 0u);
}

TEST(ParseJsonInput, LeavesSyntaxErrorsToTheCaller) {
    EXPECT_EQ(error_of("{\"a\": no}").rfind("json: parse error at line 1, column 8", 0), 0u) << error_of("{\"a\": no}");
    EXPECT_EQ(error_of("[1e999]").rfind("json: number overflow parsing '1e999'", 0), 0u) << error_of("[1e999]");
}

TEST(JsonErrorReason, CutsTheQuotedToken) {
    const std::string long_token = "\"" + std::string(1 << 20, 'x');  // no closing quote
    const std::string reason = error_of("{" + long_token);
    EXPECT_NE(reason.find("last read: '\"xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...'"), std::string::npos) << reason;
    EXPECT_LT(reason.size(), 300u) << reason;
    EXPECT_NE(reason.find("; expected"), std::string::npos) << reason;
    const std::string number = error_of("[1" + std::string(400, '0') + "]");
    EXPECT_NE(number.find("number overflow parsing '1000000000000000000000000000000000000000...'"),
              std::string::npos)
        << number;
    // A token that holds what follows a token ("'; expected ..."): found by the fuzzer.
    const std::string tricky = error_of("{\"a\": \"" + std::string(100, 'y') + "'; expected " + std::string(600, 'z') + "\\q\"}");
    EXPECT_LT(tricky.size(), 320u) << tricky;
    EXPECT_NE(tricky.find("last read: '\"yyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyyy...'"), std::string::npos) << tricky;
    // Short tokens stay as the library wrote them.
    EXPECT_NE(error_of("[tru]").find("invalid literal; last read: '[tru]'"), std::string::npos) << error_of("[tru]");
}

TEST(JsonExcerpt, ShortValuesWhole) {
    EXPECT_EQ(json_excerpt(json::parse(R"({"a": [1, 2.5, true, null], "b": "x"})")),
              R"({"a":[1,2.5,true,null],"b":"x"})");
    EXPECT_EQ(json_excerpt(json("tab\there")), "\"tab\\x09here\"");
    EXPECT_EQ(json_excerpt(json::array()), "[]");
}

TEST(JsonExcerpt, LongAndDeepValuesCut) {
    EXPECT_EQ(json_excerpt(json(std::string(1000, 'y'))), "\"" + std::string(39, 'y') + "...");
    json deep = json::array();
    for (int i = 0; i < 100000; ++i) deep = json::array({std::move(deep)});
    EXPECT_EQ(json_excerpt(deep), std::string(40, '[') + "...");
    json wide = json::array();
    for (int i = 0; i < 100000; ++i) wide.push_back(i);
    EXPECT_EQ(json_excerpt(wide), "[0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,1...");
}

}  // namespace
}  // namespace posesketch
