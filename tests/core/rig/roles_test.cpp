#include "rig/roles.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

TEST(Roles, NamesRoundTripAndAreDistinct) {
    std::set<std::string> seen;
    for (int i = 0; i < kRoleCount; ++i) {
        const Role r = static_cast<Role>(i);
        const std::string name = role_name(r);
        EXPECT_TRUE(seen.insert(name).second) << name;
        ASSERT_TRUE(role_from_name(name).has_value()) << name;
        EXPECT_EQ(*role_from_name(name), r);
    }
    EXPECT_EQ(seen.size(), 15u);
}

TEST(Roles, SpellingsAreTheSketchJointNames) {
    EXPECT_STREQ(role_name(Role::pelvis), "pelvis");
    EXPECT_STREQ(role_name(Role::right_shoulder), "right_shoulder");
    EXPECT_STREQ(role_name(Role::left_ankle), "left_ankle");
    EXPECT_FALSE(role_from_name("Pelvis").has_value());
    EXPECT_FALSE(role_from_name("").has_value());
    EXPECT_FALSE(role_from_name("right_upper_arm").has_value());
}

// METHOD §1's table, written out again here rather than derived.
TEST(Bones, EndsFollowTheMethodTable) {
    struct Row {
        const char* bone;
        const char* from;
        const char* to;
    };
    const Row table[kBoneCount] = {
        {"right_upper_arm", "right_shoulder", "right_elbow"},
        {"right_forearm", "right_elbow", "right_wrist"},
        {"left_upper_arm", "left_shoulder", "left_elbow"},
        {"left_forearm", "left_elbow", "left_wrist"},
        {"right_thigh", "right_hip", "right_knee"},
        {"right_shin", "right_knee", "right_ankle"},
        {"left_thigh", "left_hip", "left_knee"},
        {"left_shin", "left_knee", "left_ankle"},
        {"torso", "pelvis", "neck"},
        {"head", "neck", "head"},
    };
    for (int b = 0; b < kBoneCount; ++b) {
        const Bone bone = static_cast<Bone>(b);
        EXPECT_STREQ(bone_name(bone), table[b].bone) << b;
        EXPECT_STREQ(role_name(bone_from(bone)), table[b].from) << b;
        EXPECT_STREQ(role_name(bone_to(bone)), table[b].to) << b;
    }
}

TEST(Parts, BonesAndNames) {
    const char* names[kPartCount] = {"right_arm", "left_arm", "right_leg", "left_leg", "torso"};
    const int bones[kPartCount][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {8, 9}};
    for (int p = 0; p < kPartCount; ++p) {
        const Part part = static_cast<Part>(p);
        EXPECT_STREQ(part_name(part), names[p]);
        ASSERT_TRUE(part_from_name(names[p]).has_value());
        EXPECT_EQ(*part_from_name(names[p]), part);
        const auto pb = part_bones(part);
        EXPECT_EQ(static_cast<int>(pb[0]), bones[p][0]);
        EXPECT_EQ(static_cast<int>(pb[1]), bones[p][1]);
    }
    EXPECT_FALSE(part_from_name("arms").has_value());
}

TEST(Roles, OutOfRangeValuesDoNotCrash) {
    EXPECT_STREQ(role_name(static_cast<Role>(99)), "unknown role");
    EXPECT_STREQ(bone_name(static_cast<Bone>(-1)), "unknown bone");
    EXPECT_STREQ(part_name(static_cast<Part>(5)), "unknown part");
}

}  // namespace
}  // namespace posesketch
