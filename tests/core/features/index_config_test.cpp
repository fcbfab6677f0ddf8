// The index configuration's JSON: the canonical stored form, what the change
// syntax accepts, and the errors it gives.
#include "features/index_config.h"

#include <array>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

// Runs apply and returns the error message, or "" when it did not throw.
std::string error_of(const std::string& json_text) {
    try {
        apply_index_config_json(IndexConfig{}, json_text);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

#define EXPECT_ERROR_MENTIONS(json_text, ...)                                              \
    do {                                                                                   \
        std::string message = error_of(json_text);                                         \
        ASSERT_FALSE(message.empty()) << "no error for " << (json_text);                   \
        for (const char* word : {__VA_ARGS__})                                             \
            EXPECT_NE(message.find(word), std::string::npos)                               \
                << "error for " << (json_text) << " was: " << message                       \
                << "; expected it to mention " << word;                                    \
    } while (0)

TEST(IndexConfigJson, DefaultIsThePapersNinetyDegreeCellsWrittenOutInPartOrder) {
    const std::string part = R"({"horizontal_deg":[90,90],"vertical_deg":[90,90]})";
    EXPECT_EQ(IndexConfig{}.to_json(),
              R"({"cells":{"right_arm":)" + part + R"(,"left_arm":)" + part + R"(,"right_leg":)" + part +
                  R"(,"left_leg":)" + part + R"(,"torso":)" + part +
                  R"(},"min_segment_seconds":0,"polar_cap_deg":0})");
}

TEST(IndexConfigJson, OneNumberSetsBothBonesOfAPart) {
    IndexConfig c = apply_index_config_json(IndexConfig{}, R"({"torso": {"vertical_deg": 30}})");
    const auto& torso = c.cells[static_cast<int>(Part::torso)];
    EXPECT_EQ(torso[0].vertical_deg, 30.0);
    EXPECT_EQ(torso[1].vertical_deg, 30.0);
    EXPECT_EQ(torso[0].horizontal_deg, 90.0);
    EXPECT_EQ(torso[1].horizontal_deg, 90.0);
    // Other parts are left as they were.
    for (int p = 0; p < 4; ++p)
        for (int b = 0; b < 2; ++b) EXPECT_EQ(c.cells[p][b].vertical_deg, 90.0) << p << "," << b;
}

TEST(IndexConfigJson, APairSetsFirstAndSecondBone) {
    IndexConfig c =
        apply_index_config_json(IndexConfig{}, R"({"left_leg": {"horizontal_deg": [45, 60], "vertical_deg": [30, 20]}})");
    const auto& leg = c.cells[static_cast<int>(Part::left_leg)];
    EXPECT_EQ(leg[0].horizontal_deg, 45.0);  // thigh
    EXPECT_EQ(leg[1].horizontal_deg, 60.0);  // shin
    EXPECT_EQ(leg[0].vertical_deg, 30.0);
    EXPECT_EQ(leg[1].vertical_deg, 20.0);
}

TEST(IndexConfigJson, AllAppliesFirstSoThatNamedPartsOverrideItWhateverTheOrder) {
    for (const char* text : {R"({"torso": {"vertical_deg": 30}, "all": {"vertical_deg": 45}})",
                             R"({"all": {"vertical_deg": 45}, "torso": {"vertical_deg": 30}})"}) {
        IndexConfig c = apply_index_config_json(IndexConfig{}, text);
        for (int p = 0; p < kPartCount; ++p)
            for (int b = 0; b < 2; ++b)
                EXPECT_EQ(c.cells[p][b].vertical_deg, p == static_cast<int>(Part::torso) ? 30.0 : 45.0)
                    << text << " part " << p;
    }
}

TEST(IndexConfigJson, ChangesApplyOntoTheBaseAndLeaveTheRestAlone) {
    IndexConfig base = apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 45}, "polar_cap_deg": 10})");
    IndexConfig c = apply_index_config_json(base, R"({"min_segment_seconds": 0.2})");
    EXPECT_EQ(c.cells, base.cells);
    EXPECT_EQ(c.polar_cap_deg, 10.0);
    EXPECT_EQ(c.min_segment_seconds, 0.2);
    EXPECT_EQ(apply_index_config_json(base, "{}"), base);
}

TEST(IndexConfigJson, TheStoredFormReadsBackAsTheSameConfig) {
    IndexConfig c;
    c.cells[0][0] = {30.0, 22.5};
    c.cells[1][1] = {70.0, 1.0};
    c.cells[4][0] = {360.0, 180.0};
    c.cells[4][1] = {1.0, 0.1 + 179.0};
    c.min_segment_seconds = 0.1;
    c.polar_cap_deg = 15.0;
    IndexConfig back = apply_index_config_json(IndexConfig{}, c.to_json());
    EXPECT_EQ(back, c);
    EXPECT_EQ(back.to_json(), c.to_json());
    // Applying the stored form onto any base gives the same config: it names every setting.
    IndexConfig other_base = apply_index_config_json(IndexConfig{}, R"({"all": {"vertical_deg": 7}, "polar_cap_deg": 3})");
    EXPECT_EQ(apply_index_config_json(other_base, c.to_json()), c);
}

TEST(IndexConfigJson, RandomConfigsRoundTripExactly) {
    std::mt19937_64 rng(20240601);
    std::uniform_real_distribution<double> horizontal(1.0, 360.0), vertical(1.0, 180.0), cap(0.0, 44.999),
        seconds(0.0, 5.0);
    for (int trial = 0; trial < 500; ++trial) {
        IndexConfig c;
        for (auto& part : c.cells)
            for (auto& bone : part) bone = {horizontal(rng), vertical(rng)};
        c.polar_cap_deg = cap(rng);
        // Some parts with their own cap, some of them equal to the shared one.
        for (auto& own : c.part_polar_cap_deg) {
            switch (rng() % 4) {
                case 0: own = cap(rng); break;
                case 1: own = c.polar_cap_deg; break;
                case 2: own = 0.0; break;
                default: break;
            }
        }
        c.min_segment_seconds = seconds(rng);
        IndexConfig back = apply_index_config_json(IndexConfig{}, c.to_json());
        ASSERT_EQ(back, c) << c.to_json();
        for (int p = 0; p < kPartCount; ++p)
            ASSERT_EQ(back.polar_cap_for(Part(p)), c.polar_cap_for(Part(p))) << c.to_json();
        ASSERT_EQ(back.to_json(), c.to_json());
    }
}

TEST(IndexConfigJson, EqualConfigsGiveIdenticalBytesHoweverTheyWereWritten) {
    IndexConfig by_all = apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 45.0, "vertical_deg": [60, 60]}})");
    IndexConfig by_parts = IndexConfig{};
    for (const char* part : {"torso", "left_leg", "right_leg", "left_arm", "right_arm"})
        by_parts = apply_index_config_json(
            by_parts, std::string(R"({"cells": {")") + part + R"(": {"vertical_deg": 60, "horizontal_deg": [45, 45]}}})");
    ASSERT_EQ(by_all, by_parts);
    EXPECT_EQ(by_all.to_json(), by_parts.to_json());
    EXPECT_NE(by_all.to_json().find(R"("horizontal_deg":[45,45],"vertical_deg":[60,60])"), std::string::npos);

    // -0 equals 0, and is written as 0.
    IndexConfig negative_zero;
    negative_zero.polar_cap_deg = -0.0;
    negative_zero.min_segment_seconds = -0.0;
    EXPECT_EQ(negative_zero.to_json(), IndexConfig{}.to_json());
    EXPECT_EQ(apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": -0.0})").to_json(), IndexConfig{}.to_json());
}

TEST(IndexConfigJson, FractionalValuesAreWrittenShortestAndIntegersWithoutFraction) {
    IndexConfig c = apply_index_config_json(IndexConfig{}, R"({"min_segment_seconds": 0.1, "polar_cap_deg": 12.0})");
    std::string text = c.to_json();
    EXPECT_NE(text.find(R"("min_segment_seconds":0.1,)"), std::string::npos) << text;
    EXPECT_NE(text.find(R"("polar_cap_deg":12})"), std::string::npos) << text;
}

TEST(IndexConfigJson, RangesIncludeTheirLimits) {
    IndexConfig c = apply_index_config_json(
        IndexConfig{},
        R"({"right_arm": {"horizontal_deg": [1, 360], "vertical_deg": [1, 180]}, "polar_cap_deg": 44.9, "min_segment_seconds": 0})");
    EXPECT_EQ(c.cells[0][0].horizontal_deg, 1.0);
    EXPECT_EQ(c.cells[0][1].horizontal_deg, 360.0);
    EXPECT_EQ(c.cells[0][1].vertical_deg, 180.0);
    EXPECT_EQ(c.polar_cap_deg, 44.9);
    // A size that does not divide the circle is allowed (it leaves a narrower last cell).
    EXPECT_EQ(apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 70}})").cells[2][1].horizontal_deg, 70.0);
}

// ---- per-part polar caps ------------------------------------------------------

const std::string kNinetyCells = R"("horizontal_deg":[90,90],"vertical_deg":[90,90])";

// The stored text with 90° cells, given each part's cells entry tail ("" or
// ",\"polar_cap_deg\":15") and the top-level cap.
std::string ninety_degree_text(const std::array<std::string, kPartCount>& part_tail, const std::string& top_cap) {
    std::string text = R"({"cells":{)";
    for (int p = 0; p < kPartCount; ++p) {
        if (p) text += ",";
        text += std::string("\"") + part_name(Part(p)) + "\":{" + kNinetyCells + part_tail[p] + "}";
    }
    return text + R"(},"min_segment_seconds":0,"polar_cap_deg":)" + top_cap + "}";
}

TEST(IndexConfigPartCaps, APartsOwnCapLeavesTheOthersAtTheSharedOne) {
    for (const char* text : {R"({"torso": {"polar_cap_deg": 15}})", R"({"cells": {"torso": {"polar_cap_deg": 15}}})"}) {
        IndexConfig c = apply_index_config_json(IndexConfig{}, text);
        EXPECT_EQ(c.polar_cap_for(Part::torso), 15.0) << text;
        for (Part p : {Part::right_arm, Part::left_arm, Part::right_leg, Part::left_leg})
            EXPECT_EQ(c.polar_cap_for(p), 0.0) << text << " " << part_name(p);
        EXPECT_EQ(c.polar_cap_deg, 0.0);
        EXPECT_EQ(c.cells, IndexConfig{}.cells);  // the cap is not a cell size
        EXPECT_EQ(c.to_json(), ninety_degree_text({"", "", "", "", R"(,"polar_cap_deg":15)"}, "0")) << text;
    }
}

TEST(IndexConfigPartCaps, WithoutOwnCapsTheStoredTextIsAsBefore) {
    // Databases written before per-part caps read, and are written, the same.
    EXPECT_EQ(IndexConfig{}.to_json(), ninety_degree_text({}, "0"));
    IndexConfig ten = apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 10})");
    EXPECT_EQ(ten.to_json(), ninety_degree_text({}, "10"));
    for (int p = 0; p < kPartCount; ++p) EXPECT_EQ(ten.polar_cap_for(Part(p)), 10.0);
}

TEST(IndexConfigPartCaps, TheTopLevelCapIsEveryPartsAndComesBeforeNamedParts) {
    IndexConfig torso_only = apply_index_config_json(IndexConfig{}, R"({"torso": {"polar_cap_deg": 15}})");
    // Onto a base with a part's own cap, a top-level cap replaces it too.
    IndexConfig c = apply_index_config_json(torso_only, R"({"polar_cap_deg": 10})");
    for (int p = 0; p < kPartCount; ++p) EXPECT_EQ(c.polar_cap_for(Part(p)), 10.0) << part_name(Part(p));
    EXPECT_EQ(c, apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 10})"));
    // In one text, named parts win whatever the order, like cell sizes.
    for (const char* text : {R"({"polar_cap_deg": 20, "torso": {"polar_cap_deg": 15}, "left_leg": {"polar_cap_deg": 0}})",
                             R"({"left_leg": {"polar_cap_deg": 0}, "torso": {"polar_cap_deg": 15}, "polar_cap_deg": 20})"}) {
        IndexConfig mixed = apply_index_config_json(torso_only, text);
        EXPECT_EQ(mixed.polar_cap_for(Part::right_arm), 20.0) << text;
        EXPECT_EQ(mixed.polar_cap_for(Part::left_arm), 20.0) << text;
        EXPECT_EQ(mixed.polar_cap_for(Part::right_leg), 20.0) << text;
        EXPECT_EQ(mixed.polar_cap_for(Part::left_leg), 0.0) << text;
        EXPECT_EQ(mixed.polar_cap_for(Part::torso), 15.0) << text;
        EXPECT_EQ(mixed.to_json(),
                  ninety_degree_text({"", "", "", R"(,"polar_cap_deg":0)", R"(,"polar_cap_deg":15)"}, "20"));
    }
    // A change without a cap keeps the parts' own caps.
    IndexConfig finer = apply_index_config_json(torso_only, R"({"all": {"vertical_deg": 45}, "min_segment_seconds": 0.1})");
    EXPECT_EQ(finer.polar_cap_for(Part::torso), 15.0);
    EXPECT_EQ(finer.polar_cap_for(Part::right_arm), 0.0);
}

TEST(IndexConfigPartCaps, AllSetsEveryPartThenNamedPartsOverrideIt) {
    for (const char* text : {R"({"all": {"polar_cap_deg": 12}, "torso": {"polar_cap_deg": 18, "vertical_deg": 30}})",
                             R"({"torso": {"vertical_deg": 30, "polar_cap_deg": 18}, "all": {"polar_cap_deg": 12}})",
                             R"({"cells": {"torso": {"polar_cap_deg": 18, "vertical_deg": 30}, "all": {"polar_cap_deg": 12}}})"}) {
        IndexConfig c = apply_index_config_json(apply_index_config_json(IndexConfig{}, R"({"left_arm": {"polar_cap_deg": 5}})"), text);
        for (int p = 0; p < 4; ++p) EXPECT_EQ(c.polar_cap_for(Part(p)), 12.0) << text << " " << part_name(Part(p));
        EXPECT_EQ(c.polar_cap_for(Part::torso), 18.0) << text;
        EXPECT_EQ(c.cells[int(Part::torso)][1].vertical_deg, 30.0) << text;
        EXPECT_EQ(c.polar_cap_deg, 12.0) << text;
    }
    // "all" comes after the top-level cap.
    IndexConfig c = apply_index_config_json(IndexConfig{}, R"({"all": {"polar_cap_deg": 7}, "polar_cap_deg": 3})");
    for (int p = 0; p < kPartCount; ++p) EXPECT_EQ(c.polar_cap_for(Part(p)), 7.0);
}

TEST(IndexConfigPartCaps, ConfigsWhosePartsUseTheSameCapsAreEqualAndWrittenAlike) {
    // The torso at 15 and the rest at 0, set three ways.
    IndexConfig own_torso = apply_index_config_json(IndexConfig{}, R"({"torso": {"polar_cap_deg": 15}})");
    IndexConfig shared_fifteen;
    shared_fifteen.polar_cap_deg = 15.0;
    for (int p = 0; p < 4; ++p) shared_fifteen.part_polar_cap_deg[p] = 0.0;
    IndexConfig every_part_own;
    every_part_own.polar_cap_deg = 33.0;  // used by no part
    every_part_own.part_polar_cap_deg = {0.0, -0.0, 0.0, 0.0, 15.0};
    EXPECT_EQ(shared_fifteen, own_torso);
    EXPECT_EQ(every_part_own, own_torso);
    EXPECT_EQ(shared_fifteen.to_json(), own_torso.to_json());
    EXPECT_EQ(every_part_own.to_json(), own_torso.to_json());
    // An own cap equal to the shared one is no own cap.
    IndexConfig redundant;
    redundant.polar_cap_deg = 10.0;
    redundant.part_polar_cap_deg[int(Part::left_leg)] = 10.0;
    IndexConfig plain;
    plain.polar_cap_deg = 10.0;
    EXPECT_EQ(redundant, plain);
    EXPECT_EQ(redundant.to_json(), ninety_degree_text({}, "10"));
    // But a different cap on one part is a different config.
    redundant.part_polar_cap_deg[int(Part::left_leg)] = 10.5;
    EXPECT_NE(redundant, plain);
}

TEST(IndexConfigPartCaps, TheTopLevelCapWrittenIsTheOneMostPartsUseTheSmallestOfATie) {
    IndexConfig c = apply_index_config_json(
        IndexConfig{}, R"({"right_arm": {"polar_cap_deg": 20}, "left_arm": {"polar_cap_deg": 20},
                           "right_leg": {"polar_cap_deg": 10}, "left_leg": {"polar_cap_deg": 10},
                           "torso": {"polar_cap_deg": 15}})");
    EXPECT_EQ(c.to_json(), ninety_degree_text({R"(,"polar_cap_deg":20)", R"(,"polar_cap_deg":20)", "", "",
                                               R"(,"polar_cap_deg":15)"},
                                              "10"));
    IndexConfig three_alike = apply_index_config_json(
        IndexConfig{}, R"({"polar_cap_deg": 2.5, "torso": {"polar_cap_deg": 15}, "left_leg": {"polar_cap_deg": 15}})");
    EXPECT_EQ(three_alike.to_json(),
              ninety_degree_text({"", "", "", R"(,"polar_cap_deg":15)", R"(,"polar_cap_deg":15)"}, "2.5"));
    // Read back: the same caps, the same text.
    for (const IndexConfig& config : {c, three_alike}) {
        IndexConfig back = apply_index_config_json(IndexConfig{}, config.to_json());
        EXPECT_EQ(back, config);
        EXPECT_EQ(back.to_json(), config.to_json());
        // The stored text names every part's cap, so any base gives the same config.
        IndexConfig other_base = apply_index_config_json(
            IndexConfig{}, R"({"polar_cap_deg": 30, "right_arm": {"polar_cap_deg": 1}, "torso": {"polar_cap_deg": 44}})");
        EXPECT_EQ(apply_index_config_json(other_base, config.to_json()), config);
    }
}

TEST(IndexConfigPartCaps, ErrorsNameThePartAndTheSetting) {
    EXPECT_ERROR_MENTIONS(R"({"torso": {"polar_cap_deg": 45}})", "torso.polar_cap_deg", "out of range", "[0, 45)");
    EXPECT_ERROR_MENTIONS(R"({"cells": {"left_leg": {"polar_cap_deg": -2}}})", "cells.left_leg.polar_cap_deg", "-2",
                          "out of range");
    EXPECT_ERROR_MENTIONS(R"({"all": {"polar_cap_deg": "15"}})", "all.polar_cap_deg", "expected a number", "string");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"polar_cap_deg": [15, 15]}})", "torso.polar_cap_deg", "expected a number");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"polar_cap": 15}})", "unknown setting", "torso.polar_cap", "polar_cap_deg");
    // A valid global cap does not excuse a bad part cap in the same change
    // (that a failed change leaves its base alone: AFailedChangeLeavesTheBaseUntouched).
    EXPECT_ERROR_MENTIONS(R"({"polar_cap_deg": 0, "torso": {"polar_cap_deg": 50}})", "torso.polar_cap_deg");
}

TEST(IndexConfigJsonErrors, NotJson) {
    EXPECT_ERROR_MENTIONS("{\"torso\": ", "index config", "not valid JSON");
    EXPECT_ERROR_MENTIONS("", "not valid JSON");
    EXPECT_ERROR_MENTIONS("torso=30", "not valid JSON");
}

TEST(IndexConfigJsonErrors, BoundedInputAndShortEchoes) {
    EXPECT_EQ(error_of("{\"torso\": " + std::string(100000, '[')), "index config: arrays and objects nest deeper than 64 levels");
    EXPECT_EQ(error_of(R"({"torso": {"vertical_deg": 30, "vertical_deg": 45}})"),
              "index config: the key 'vertical_deg' is given twice in one object");
    EXPECT_EQ(error_of(std::string("{}\0x", 4)).rfind("index config: a NUL byte at byte 2", 0), 0u);
    const std::string m = error_of(R"({"torso": {"vertical_deg": ")" + std::string(1 << 20, 'q') + R"("}})");
    EXPECT_EQ(m, "index config: torso.vertical_deg: expected one number or a pair [first, second], got string \"" +
                     std::string(39, 'q') + "...");
    EXPECT_EQ(error_of(R"({")" + std::string(1 << 20, 'p') + R"(": 1})").rfind("index config: unknown setting 'ppp", 0), 0u);
    EXPECT_LT(error_of(R"({")" + std::string(1 << 20, 'p') + R"(": 1})").size(), 300u);
}

TEST(IndexConfigJsonErrors, NotAnObject) {
    EXPECT_ERROR_MENTIONS("[90, 90]", "expected a JSON object", "array");
    EXPECT_ERROR_MENTIONS("90", "expected a JSON object", "number");
    EXPECT_ERROR_MENTIONS("null", "expected a JSON object");
}

TEST(IndexConfigJsonErrors, UnknownPartOrSetting) {
    EXPECT_ERROR_MENTIONS(R"({"cells": {"rightarm": {"vertical_deg": 30}}})", "unknown part", "rightarm", "right_arm");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"vertical": 30}})", "unknown setting", "torso.vertical", "vertical_deg");
    EXPECT_ERROR_MENTIONS(R"({"min_segment_frames": 3})", "unknown setting", "min_segment_frames");
    EXPECT_ERROR_MENTIONS(R"({"Torso": {"vertical_deg": 30}})", "unknown setting", "Torso");
}

TEST(IndexConfigJsonErrors, WrongType) {
    EXPECT_ERROR_MENTIONS(R"({"torso": 30})", "torso", "expected an object");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"vertical_deg": "30"}})", "torso.vertical_deg", "one number or a pair", "string");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"vertical_deg": true}})", "torso.vertical_deg", "boolean");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"vertical_deg": [30]}})", "torso.vertical_deg", "pair", "array of 1");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"vertical_deg": [30, 30, 30]}})", "array of 3");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"vertical_deg": [30, null]}})", "torso.vertical_deg[1]", "expected a number");
    EXPECT_ERROR_MENTIONS(R"({"cells": [1, 2]})", "cells", "expected an object");
    EXPECT_ERROR_MENTIONS(R"({"min_segment_seconds": "0.1"})", "min_segment_seconds", "expected a number");
    EXPECT_ERROR_MENTIONS(R"({"polar_cap_deg": [10]})", "polar_cap_deg", "expected a number");
}

TEST(IndexConfigJsonErrors, OutOfRange) {
    EXPECT_ERROR_MENTIONS(R"({"torso": {"horizontal_deg": 0}})", "torso.horizontal_deg", "out of range", "[1, 360]");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"horizontal_deg": 0.5}})", "out of range");
    EXPECT_ERROR_MENTIONS(R"({"torso": {"horizontal_deg": 361}})", "out of range", "[1, 360]");
    EXPECT_ERROR_MENTIONS(R"({"all": {"vertical_deg": 181}})", "all.vertical_deg", "out of range", "[1, 180]");
    EXPECT_ERROR_MENTIONS(R"({"right_leg": {"vertical_deg": [30, -5]}})", "right_leg.vertical_deg[1]", "-5", "[1, 180]");
    EXPECT_ERROR_MENTIONS(R"({"polar_cap_deg": 45})", "polar_cap_deg", "out of range", "[0, 45)");
    EXPECT_ERROR_MENTIONS(R"({"polar_cap_deg": -1})", "polar_cap_deg", "out of range");
    EXPECT_ERROR_MENTIONS(R"({"min_segment_seconds": -0.1})", "min_segment_seconds", "out of range");
    EXPECT_ERROR_MENTIONS(R"({"min_segment_seconds": 1e999})", "1e999");
}

TEST(IndexConfigJsonErrors, AFailedChangeLeavesTheBaseUntouched) {
    IndexConfig base = apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 5})");
    IndexConfig copy = base;
    EXPECT_THROW(apply_index_config_json(base, R"({"torso": {"vertical_deg": 30}, "polar_cap_deg": 99})"),
                 std::invalid_argument);
    EXPECT_EQ(base, copy);
}

}  // namespace
}  // namespace posesketch
