// Telling the up axis from a skeleton: the pose's pelvis-to-head line, the
// rest pose from the offsets, and the choice (forced or detected) with the
// warnings it gives.
#include "ingest/up_axis_detection.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

// Joint 0 the pelvis, joint 1 the neck, joint 2 the head.
RigMapping torso_mapping() {
    RigMapping m;
    m.joint[static_cast<int>(Role::pelvis)] = 0;
    m.joint[static_cast<int>(Role::neck)] = 1;
    m.joint[static_cast<int>(Role::head)] = 2;
    return m;
}

std::optional<UpAxis> up_of_torso(const glm::dvec3& pelvis_to_head) {
    return up_axis_of_pose(torso_mapping(), {glm::dvec3(3, 1, -2), glm::dvec3(0.0), glm::dvec3(3, 1, -2) + pelvis_to_head});
}

TEST(UpAxisOfPose, TheAxisTheTorsoStandsAlong) {
    EXPECT_EQ(up_of_torso({0, 60, 3}), UpAxis::y);
    EXPECT_EQ(up_of_torso({0, -3, 60}), UpAxis::z);
    // Leaning or bowing up to 45° still stands along the axis.
    EXPECT_EQ(up_of_torso({0, 1, 0.99}), UpAxis::y);
    EXPECT_EQ(up_of_torso({0.99, 0, 1}), UpAxis::z);
    // No answer: lying along X (Bandai's rest pose), upside down, at 45°,
    // of no length, not finite.
    EXPECT_EQ(up_of_torso({60, -0.5, 0}), std::nullopt);
    EXPECT_EQ(up_of_torso({0, -60, 0}), std::nullopt);
    EXPECT_EQ(up_of_torso({0, 0, -60}), std::nullopt);
    EXPECT_EQ(up_of_torso({0, 1, 1}), std::nullopt);
    EXPECT_EQ(up_of_torso({0, 0, 0}), std::nullopt);
    EXPECT_EQ(up_of_torso({0, std::numeric_limits<double>::quiet_NaN(), 1}), std::nullopt);
    EXPECT_EQ(up_of_torso({0, std::numeric_limits<double>::infinity(), 1}), std::nullopt);
}

TEST(UpAxisOfPose, HeadElseNeckAndAPelvisAreNeeded) {
    RigMapping m = torso_mapping();
    const std::vector<glm::dvec3> world = {glm::dvec3(0.0), glm::dvec3(0, 0, 50), glm::dvec3(0, 60, 0)};
    EXPECT_EQ(up_axis_of_pose(m, world), UpAxis::y);  // the head
    m.joint[static_cast<int>(Role::head)] = -1;
    EXPECT_EQ(up_axis_of_pose(m, world), UpAxis::z);  // the neck
    m.joint[static_cast<int>(Role::neck)] = -1;
    EXPECT_EQ(up_axis_of_pose(m, world), std::nullopt);
    m = torso_mapping();
    m.joint[static_cast<int>(Role::pelvis)] = -1;
    EXPECT_EQ(up_axis_of_pose(m, world), std::nullopt);
    m = torso_mapping();
    m.joint[static_cast<int>(Role::head)] = 7;  // outside the pose
    EXPECT_EQ(up_axis_of_pose(m, world), std::nullopt);
}

// Root, a spine joint, the neck, the head: offsets summed down the chain.
Skeleton chain(const glm::dvec3& spine, const glm::dvec3& neck, const glm::dvec3& head) {
    Skeleton s;
    const glm::dvec3 offsets[] = {glm::dvec3(5, 90, 5), spine, neck, head};
    for (int j = 0; j < 4; ++j) {
        Joint joint;
        joint.name = "j" + std::to_string(j);
        joint.parent = j - 1;
        joint.offset = offsets[j];
        s.joints.push_back(joint);
    }
    return s;
}

TEST(UpAxisOfRestPose, OffsetsSummedFromThePelvisToTheHead) {
    RigMapping m;
    m.joint[static_cast<int>(Role::pelvis)] = 0;
    m.joint[static_cast<int>(Role::neck)] = 2;
    m.joint[static_cast<int>(Role::head)] = 3;
    EXPECT_EQ(up_axis_of_rest_pose(chain({0, 10, 0}, {1, 40, 2}, {-1, 10, 1}), m), UpAxis::y);
    EXPECT_EQ(up_axis_of_rest_pose(chain({0, 0, 10}, {1, -2, 40}, {-1, -1, 10}), m), UpAxis::z);
    // Each piece alone points elsewhere; their sum decides.
    EXPECT_EQ(up_axis_of_rest_pose(chain({30, 0, 0}, {-30, 0, 5}, {0, 0, 10}), m), UpAxis::z);
    // A rest pose of zero offsets says nothing.
    EXPECT_EQ(up_axis_of_rest_pose(chain({0, 0, 0}, {0, 0, 0}, {0, 0, 0}), m), std::nullopt);
}

TEST(ChooseUpAxis, DetectedForcedAndTheWarnings) {
    std::vector<ClipWarning> warnings;
    EXPECT_EQ(choose_up_axis(std::nullopt, {UpAxis::z, "rest pose"}, true, warnings), UpAxis::z);
    EXPECT_EQ(choose_up_axis(std::nullopt, {UpAxis::y, "first frame"}, true, warnings), UpAxis::y);
    EXPECT_EQ(choose_up_axis(UpAxis::z, {UpAxis::z, "rest pose"}, true, warnings), UpAxis::z);
    EXPECT_EQ(choose_up_axis(UpAxis::y, {std::nullopt, "first frame"}, true, warnings), UpAxis::y);
    EXPECT_TRUE(warnings.empty());

    // A forced axis the skeleton disagrees with is used, and said so.
    EXPECT_EQ(choose_up_axis(UpAxis::z, {UpAxis::y, "rest pose"}, true, warnings), UpAxis::z);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].kind, WarningKind::up_axis);
    EXPECT_EQ(warnings[0].line, 0);
    EXPECT_EQ(warning_text("a.bvh", warnings[0]),
              "a.bvh: warning: up axis z was given, but the skeleton stands along +Y (pelvis to head, rest pose); "
              "indexed with z as given (leave the up axis to auto to use y)");
    warnings.clear();
    EXPECT_EQ(choose_up_axis(UpAxis::y, {UpAxis::z, "first frame"}, false, warnings), UpAxis::y);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].message.find("stands along +Z (pelvis to head, first frame)"), std::string::npos);

    // Nothing to tell: Y, with a warning only where the axis matters.
    warnings.clear();
    EXPECT_EQ(choose_up_axis(std::nullopt, {std::nullopt, "first frame"}, true, warnings), UpAxis::y);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].message,
              "the skeleton stands along neither +Y nor +Z (pelvis to head, rest pose and first frame); indexed "
              "with y (give the up axis, y or z, to choose)");
    warnings.clear();
    EXPECT_EQ(choose_up_axis(std::nullopt, {std::nullopt, "rest pose"}, false, warnings), UpAxis::y);
    EXPECT_TRUE(warnings.empty());
}

TEST(ParseUpSetting, AutoYOrZ) {
    std::optional<UpAxis> setting = UpAxis::y;
    EXPECT_TRUE(parse_up_setting("auto", setting));
    EXPECT_EQ(setting, std::nullopt);
    EXPECT_TRUE(parse_up_setting("Z", setting));
    EXPECT_EQ(setting, UpAxis::z);
    EXPECT_TRUE(parse_up_setting("y", setting));
    EXPECT_EQ(setting, UpAxis::y);
    for (const char* bad : {"", "x", "up", "yz", "automatic"}) EXPECT_FALSE(parse_up_setting(bad, setting)) << bad;
    EXPECT_EQ(setting, UpAxis::y);
}

}  // namespace
}  // namespace posesketch
