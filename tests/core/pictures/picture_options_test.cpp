// The options of the picture functions: defaults, each option, and the
// errors a user meets.
#include "pictures/picture_options.h"

#include <gtest/gtest.h>

namespace posesketch {
namespace {

std::string error_of(const std::string& json, PictureKind kind) {
    try {
        parse_picture_options(json, kind);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(PictureOptions, EmptyOrNullGiveTheDefaults) {
    for (const char* text : {"", "  ", "null", "{}"}) {
        const PictureOptions o = parse_picture_options(text, PictureKind::pose);
        EXPECT_FALSE(o.view.from_above);
        EXPECT_EQ(o.view.degrees, 0.0);
        EXPECT_EQ(o.size, kDefaultPictureSize);
        EXPECT_FALSE(o.sketch);
        EXPECT_FALSE(o.y_down);
        EXPECT_EQ(o.poses, kDefaultStripPoses);
    }
}

TEST(PictureOptions, ViewsByNameAndByDegrees) {
    EXPECT_EQ(parse_picture_options(R"({"view": "side"})", PictureKind::pose).view.degrees, 90.0);
    EXPECT_TRUE(parse_picture_options(R"({"view": "top"})", PictureKind::motion).view.from_above);
    EXPECT_EQ(parse_picture_options(R"({"view": 30})", PictureKind::pose).view.degrees, 30.0);
    EXPECT_EQ(parse_picture_options(R"({"view": -90})", PictureKind::pose).view.degrees, 270.0);
    EXPECT_EQ(parse_picture_options(R"({"view": 720})", PictureKind::pose).view.degrees, 0.0);
    EXPECT_NE(error_of(R"({"view": "back"})", PictureKind::pose).find("option 'view' must be"), std::string::npos);
    EXPECT_NE(error_of(R"({"view": true})", PictureKind::pose).find("got true"), std::string::npos);
}

TEST(PictureOptions, SizeAndPosesAreWholeNumbersInRange) {
    EXPECT_EQ(parse_picture_options(R"({"size": 320})", PictureKind::sketch).size, 320);
    EXPECT_EQ(parse_picture_options(R"({"size": 320.0})", PictureKind::sketch).size, 320);
    EXPECT_EQ(parse_picture_options(R"({"poses": 8})", PictureKind::motion).poses, 8);
    EXPECT_EQ(error_of(R"({"size": 10})", PictureKind::pose),
              "option 'size' must be a whole number from 32 to 4096, got 10");
    EXPECT_EQ(error_of(R"({"size": "big"})", PictureKind::pose),
              "option 'size' must be a whole number from 32 to 4096, got a string");
    EXPECT_EQ(error_of(R"({"poses": 0})", PictureKind::motion),
              "option 'poses' must be a whole number from 1 to 100, got 0");
    EXPECT_EQ(error_of(R"({"poses": 2.5})", PictureKind::motion),
              "option 'poses' must be a whole number from 1 to 100, got 2.5");
}

TEST(PictureOptions, EachFunctionTakesOnlyItsOwnOptions) {
    EXPECT_EQ(error_of(R"({"poses": 3})", PictureKind::pose),
              "unknown option 'poses'; the options of pose_svg are view, size, sketch, y_down (or canvas)");
    EXPECT_EQ(error_of(R"({"view": "side"})", PictureKind::sketch),
              "unknown option 'view'; the options of sketch_svg are size, y_down (or canvas)");
    EXPECT_EQ(error_of(R"({"sketch": {}})", PictureKind::motion),
              "unknown option 'sketch'; the options of motion_svg are view, size, poses");
    EXPECT_EQ(error_of(R"({"szie": 100})", PictureKind::pose).rfind("unknown option 'szie'", 0), 0u);
}

TEST(PictureOptions, NotJsonOrNotAnObjectSaySo) {
    EXPECT_EQ(error_of("{", PictureKind::pose).rfind("options are not valid JSON: ", 0), 0u);
    EXPECT_EQ(error_of("[1]", PictureKind::pose), "options must be a JSON object, got an array");
}

TEST(PictureOptions, TheSketchIsAnObjectOrAStringAndReadLikeSketchSearch) {
    const char* arms = R"("right_shoulder": [-1, 0], "right_elbow": [-2, 0], "right_wrist": [-3, 1])";
    const PictureOptions a = parse_picture_options(std::string(R"({"sketch": {)") + arms + "}}", PictureKind::pose);
    ASSERT_TRUE(a.sketch);
    EXPECT_EQ(*a.sketch->joints[static_cast<int>(Role::right_wrist)], glm::dvec2(-3, 1));
    const PictureOptions b = parse_picture_options(
        R"({"y_down": true, "sketch": "{\"right_shoulder\": [-1, 0], \"right_elbow\": [-2, 0], \"right_wrist\": [-3, 1]}"})",
        PictureKind::pose);
    ASSERT_TRUE(b.sketch);
    EXPECT_TRUE(b.y_down);
    EXPECT_EQ(*b.sketch->joints[static_cast<int>(Role::right_wrist)], glm::dvec2(-3, -1));  // read y down
    EXPECT_EQ(error_of(R"({"sketch": {"hed": [0, 1]}})", PictureKind::pose).rfind("option 'sketch': unknown joint name 'hed'", 0),
              0u);
    EXPECT_EQ(error_of(R"({"sketch": 3})", PictureKind::pose).rfind("option 'sketch' must be a drawing", 0), 0u);
}

TEST(PictureOptions, YDownAndCanvasMustAgree) {
    EXPECT_TRUE(parse_picture_options(R"({"canvas": true})", PictureKind::sketch).y_down);
    EXPECT_EQ(error_of(R"({"y_down": true, "canvas": false})", PictureKind::sketch),
              "options 'y_down' and 'canvas' mean the same and must not disagree");
    EXPECT_EQ(error_of(R"({"y_down": 1})", PictureKind::sketch), "option 'y_down' must be true or false, got 1");
}

}  // namespace
}  // namespace posesketch
