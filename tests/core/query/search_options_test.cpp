// The options of a search and their JSON (query/search_options.h): defaults,
// every option, bounded input and short echoes, errors.
#include "query/search_options.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

std::string options_error(const std::string& json) {
    try {
        parse_search_options(json);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(SearchOptionsParse, BoundedInputAndShortEchoes) {
    EXPECT_EQ(options_error(std::string(100000, '[')), "search options: arrays and objects nest deeper than 64 levels");
    EXPECT_EQ(options_error(R"({"limit": 5, "limit": 6})"), "search options: the key 'limit' is given twice in one object");
    EXPECT_EQ(options_error(std::string("{\"limit\": 5}\0{\"limit\": 0}", 26)).rfind("search options: a NUL byte at byte 12", 0), 0u);
    const std::string huge(1 << 20, 'z');
    std::string m = options_error(R"({")" + huge + R"(": 1})");
    EXPECT_EQ(m.rfind("unknown search option 'zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz...'; the options are", 0), 0u) << m.substr(0, 200);
    m = options_error(R"({"rank": ")" + huge + R"("})");
    EXPECT_EQ(m, "search option 'rank' must be \"paper\" or \"shape\", got \"zzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzzz...") << m.substr(0, 200);
}

TEST(SearchOptionsParse, DefaultsAndEveryOption) {
    for (const char* empty : {"", "  ", "{}", "null"}) {
        const SearchOptions d = parse_search_options(empty);
        EXPECT_EQ(d.limit, 100) << empty;
        EXPECT_EQ(d.min_frames, 1);
        // The default: the shape ranking with its 20° tolerance.
        EXPECT_DOUBLE_EQ(d.tolerance_deg, 20.0);
        EXPECT_EQ(d.rank, RankMode::shape);
        EXPECT_FALSE(d.canvas_coordinates);
    }
    // Without tolerance_deg the tolerance follows the rank; a given one is kept.
    EXPECT_DOUBLE_EQ(parse_search_options(R"({"rank": "paper"})").tolerance_deg, 10.0);
    EXPECT_DOUBLE_EQ(parse_search_options(R"({"rank": "shape"})").tolerance_deg, 20.0);
    EXPECT_DOUBLE_EQ(parse_search_options(R"({"rank": "paper", "tolerance_deg": 15})").tolerance_deg, 15.0);
    EXPECT_DOUBLE_EQ(parse_search_options(R"({"tolerance_deg": 15, "rank": "paper"})").tolerance_deg, 15.0);
    const SearchOptions o = parse_search_options(
        R"({"limit": 20, "min_frames": 3, "tolerance_deg": 5.5, "rank": "shape", "y_down": true})");
    EXPECT_EQ(o.limit, 20);
    EXPECT_EQ(o.min_frames, 3);
    EXPECT_DOUBLE_EQ(o.tolerance_deg, 5.5);
    EXPECT_EQ(o.rank, RankMode::shape);
    EXPECT_TRUE(o.canvas_coordinates);
    EXPECT_TRUE(parse_search_options(R"({"canvas": true})").canvas_coordinates);
    EXPECT_TRUE(parse_search_options(R"({"canvas": true, "y_down": true})").canvas_coordinates);
    EXPECT_EQ(parse_search_options(R"({"limit": 100000.0})").limit, 100000);
    EXPECT_DOUBLE_EQ(parse_search_options(R"({"tolerance_deg": 0})").tolerance_deg, 0.0);
    EXPECT_DOUBLE_EQ(parse_search_options(R"({"tolerance_deg": 45})").tolerance_deg, 45.0);
    EXPECT_STREQ(rank_mode_name(RankMode::paper), "paper");
    EXPECT_STREQ(rank_mode_name(RankMode::shape), "shape");
}

TEST(SearchOptionsParse, Errors) {
    auto has = [](const std::string& json, const std::string& part) {
        const std::string m = options_error(json);
        EXPECT_NE(m.find(part), std::string::npos) << json << " -> " << m;
    };
    has(R"({"limit": )", "search options are not valid JSON: parse error at line 1, column");
    has("[1]", "search options must be a JSON object, got an array");
    has(R"({"limt": 5})", "unknown search option 'limt'");
    has(R"({"limit": 0})", "'limit' must be a whole number in [1, 100000], got 0");
    has(R"({"limit": 100001})", "'limit' must be a whole number in [1, 100000], got 100001");
    has(R"({"limit": 2.5})", "'limit' must be a whole number in [1, 100000], got 2.5");
    has(R"({"limit": "10"})", "'limit' must be a whole number in [1, 100000], got a string");
    has(R"({"limit": 1e999})", "out of range");
    has(R"({"min_frames": 0})", "'min_frames' must be a whole number in [1, ");
    has(R"({"min_frames": true})", "'min_frames' must be a whole number in [1, 1000000000], got true");
    has(R"({"tolerance_deg": -1})", "'tolerance_deg' must be a number of degrees in [0, 45], got -1");
    has(R"({"tolerance_deg": 46})", "'tolerance_deg' must be a number of degrees in [0, 45], got 46");
    has(R"({"tolerance_deg": null})", "'tolerance_deg' must be a number of degrees in [0, 45], got null");
    has(R"({"rank": "best"})", "'rank' must be \"paper\" or \"shape\", got \"best\"");
    has(R"({"rank": 1})", "'rank' must be \"paper\" or \"shape\", got 1");
    has(R"({"y_down": "yes"})", "'y_down' must be true or false, got a string");
    has(R"({"canvas": 1})", "'canvas' must be true or false, got 1");
    has(R"({"canvas": true, "y_down": false})", "'y_down' and 'canvas' mean the same and must not disagree");
}

std::string sequence_error(const std::string& json) {
    try {
        parse_sequence_options(json);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(SequenceOptionsParse, DefaultsGapsAndErrors) {
    const SequenceOptions d = parse_sequence_options("");
    EXPECT_DOUBLE_EQ(d.max_gap_s, 1.0);
    EXPECT_DOUBLE_EQ(d.min_gap_s, 0.0);
    EXPECT_EQ(d.pose_limit, 1000);
    EXPECT_EQ(d.search.limit, 100);
    EXPECT_EQ(d.search.rank, RankMode::shape);
    EXPECT_DOUBLE_EQ(d.search.tolerance_deg, 20.0);

    const SequenceOptions o = parse_sequence_options(
        R"({"max_gap_s": 0.5, "min_gap_s": 0.25, "pose_limit": 50, "limit": 7, "rank": "paper", "y_down": true})");
    EXPECT_DOUBLE_EQ(o.max_gap_s, 0.5);
    EXPECT_DOUBLE_EQ(o.min_gap_s, 0.25);
    EXPECT_EQ(o.pose_limit, 50);
    EXPECT_EQ(o.search.limit, 7);
    EXPECT_EQ(o.search.rank, RankMode::paper);
    EXPECT_DOUBLE_EQ(o.search.tolerance_deg, 10.0);
    EXPECT_TRUE(o.search.canvas_coordinates);

    EXPECT_EQ(sequence_error(R"({"max_gap": 1})"),
              "unknown search option 'max_gap'; the options are limit, min_frames, tolerance_deg, rank, distinct_s, "
              "mirror, view_deg, view_tolerance_deg, length_weight_deg, y_down (or canvas), max_gap_s, min_gap_s, pose_limit");
    EXPECT_EQ(sequence_error(R"({"max_gap_s": -1})"), "search option 'max_gap_s' must be a number of seconds in [0, 60], got -1");
    EXPECT_EQ(sequence_error(R"({"min_gap_s": "0"})"), "search option 'min_gap_s' must be a number of seconds in [0, 60], got a string");
    EXPECT_EQ(sequence_error(R"({"max_gap_s": 61})"), "search option 'max_gap_s' must be a number of seconds in [0, 60], got 61");
    EXPECT_EQ(sequence_error(R"({"min_gap_s": 2})"), "search option 'min_gap_s' (2.0) must not exceed 'max_gap_s' (1.0)");
    EXPECT_EQ(sequence_error(R"({"pose_limit": 0})"), "search option 'pose_limit' must be a whole number in [1, 100000], got 0");
    // The single search knows none of them.
    EXPECT_EQ(options_error(R"({"max_gap_s": 1})").rfind("unknown search option 'max_gap_s'; the options are limit", 0), 0u);
    EXPECT_EQ(options_error(R"({"max_gap_s": 1})").find("pose_limit"), std::string::npos);
}

}  // namespace
}  // namespace posesketch
