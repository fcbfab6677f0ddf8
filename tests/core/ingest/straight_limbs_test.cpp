// The check for limbs straight through a whole clip: its angle and share
// thresholds, short clips, bones of no length, and the warning's words.
#include "ingest/straight_limbs.h"

#include <cmath>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// Every limb's first bone straight down; the second bent by bend_deg (in
// the plane of down and forward).
BoneFrame frame_bent(double bend_deg) {
    BoneFrame f{};
    const glm::vec3 down(0, -30, 0);
    const glm::vec3 bent(0, static_cast<float>(-25 * std::cos(bend_deg * kDegree)),
                         static_cast<float>(25 * std::sin(bend_deg * kDegree)));
    for (int part = 0; part < 4; ++part) {
        const auto bones = part_bones(static_cast<Part>(part));
        f.bones[static_cast<int>(bones[0])] = down;
        f.bones[static_cast<int>(bones[1])] = bent;
    }
    f.root_vector = glm::vec3(0, 0, 1);
    return f;
}

TEST(StraightLimbCheck, AStraightFrameIsWithinHalfADegree) {
    StraightLimbCheck check;
    check.add_frame(frame_bent(0.0));
    check.add_frame(frame_bent(0.49));
    check.add_frame(frame_bent(0.51));
    check.add_frame(frame_bent(179.9));  // folded back on itself: in line, but not straight
    BoneFrame zero = frame_bent(0.0);
    zero.bones[static_cast<int>(Bone::left_forearm)] = glm::vec3(0.0f);
    check.add_frame(zero);
    EXPECT_EQ(check.frames(), 5);
    EXPECT_EQ(check.straight_frames(0), 3);
    EXPECT_EQ(check.straight_frames(1), 2);  // its forearm of no length is not counted
}

Skeleton named_limbs(RigMapping& m) {
    Skeleton s;
    for (int r = 0; r < kRoleCount; ++r) {
        Joint j;
        j.name = std::string("J_") + role_name(static_cast<Role>(r));
        j.parent = r - 1;
        s.joints.push_back(j);
        m.joint[r] = r;
    }
    return s;
}

TEST(StraightLimbCheck, ReportsALimbStraightInNinetyNinePercentOfTheFrames) {
    RigMapping m;
    const Skeleton s = named_limbs(m);
    StraightLimbCheck check;
    for (int f = 0; f < 199; ++f) check.add_frame(frame_bent(0.0));
    check.add_frame(frame_bent(30.0));  // 199 of 200 straight
    std::vector<ClipWarning> warnings;
    check.report(s, m, warnings);
    ASSERT_EQ(warnings.size(), 4u);
    EXPECT_EQ(warnings[0].kind, WarningKind::straight_limb);
    EXPECT_EQ(warnings[0].line, 0);
    EXPECT_EQ(warnings[0].message,
              "right arm: right_upper_arm and right_forearm in line (within 0.5°) in 199 of 200 frames, but no real "
              "elbow stays straight through a take: check the rig mapping (right_shoulder 'J_right_shoulder', "
              "right_elbow 'J_right_elbow', right_wrist 'J_right_wrist') or give the roles");
    EXPECT_EQ(warnings[3].message.substr(0, 43), "left leg: left_thigh and left_shin in line ");
    EXPECT_NE(warnings[3].message.find("no real knee"), std::string::npos);

    // Two bent frames in 200: 99.0% is still reported, 98.5% is not.
    StraightLimbCheck mostly;
    for (int f = 0; f < 198; ++f) mostly.add_frame(frame_bent(0.0));
    mostly.add_frame(frame_bent(30.0));
    mostly.add_frame(frame_bent(30.0));
    warnings.clear();
    mostly.report(s, m, warnings);
    EXPECT_EQ(warnings.size(), 4u);
    mostly.add_frame(frame_bent(30.0));
    mostly.add_frame(frame_bent(30.0));
    mostly.add_frame(frame_bent(30.0));
    warnings.clear();
    mostly.report(s, m, warnings);
    EXPECT_TRUE(warnings.empty());
}

TEST(StraightLimbCheck, ClipsOfFewerThanTenFramesAreNotJudged) {
    RigMapping m;
    const Skeleton s = named_limbs(m);
    StraightLimbCheck check;
    std::vector<ClipWarning> warnings;
    for (int f = 0; f < 9; ++f) check.add_frame(frame_bent(0.0));
    check.report(s, m, warnings);
    EXPECT_TRUE(warnings.empty());
    check.add_frame(frame_bent(0.0));
    check.report(s, m, warnings);
    EXPECT_EQ(warnings.size(), 4u);
}

}  // namespace
}  // namespace posesketch
