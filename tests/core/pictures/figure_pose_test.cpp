// A frame's stick figure: anchors where the kinematics puts them, every other
// joint at the end of the stored bone before it.
#include "pictures/figure_pose.h"

#include <gtest/gtest.h>

#include "../extension/test_clips.h"
#include "bvh/bvh_reader.h"
#include "features/kinematics.h"

namespace posesketch {
namespace {

struct Solved {
    Skeleton skeleton;
    RigMapping mapping;
    std::vector<glm::dvec3> world;
    BoneFrame features;
};

Solved solve_frame(int frame) {
    const testing::GeneratedClip clip = testing::make_clip({});
    MemorySource source(clip.text);
    BvhReader reader(source, "test.bvh");
    Solved s;
    s.skeleton = reader.read_header();
    s.mapping = map_rig(s.skeleton);
    ForwardKinematics fk(s.skeleton);
    fk.solve(clip.values[frame].data(), s.world);
    s.features = extract_bone_frame(s.mapping, s.world, UpAxis::y, nullptr);
    return s;
}

TEST(FigurePose, AnchorsComeFromTheKinematicsAndBonesAreTheStoredOnes) {
    const Solved s = solve_frame(3);
    const FigurePose pose = figure_pose(s.mapping, s.world, s.features, UpAxis::y);
    for (Role r : {Role::pelvis, Role::left_hip, Role::right_hip, Role::left_shoulder, Role::right_shoulder})
        EXPECT_EQ(pose.joints[static_cast<int>(r)], s.world[s.mapping[r]]) << role_name(r);
    for (int b = 0; b < kBoneCount; ++b) {
        const Bone bone = static_cast<Bone>(b);
        const glm::dvec3 drawn = pose.joints[static_cast<int>(bone_to(bone))] - pose.joints[static_cast<int>(bone_from(bone))];
        // The stored float bone, up to the rounding of one addition and subtraction.
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(drawn[k], s.features.bones[b][k], 1e-12) << bone_name(bone);
    }
    // Every joint within float rounding of the kinematics.
    for (int r = 0; r < kRoleCount; ++r) {
        const glm::dvec3 d = pose.joints[r] - s.world[s.mapping[static_cast<Role>(r)]];
        EXPECT_LT(std::abs(d.x) + std::abs(d.y) + std::abs(d.z), 1e-4) << role_name(static_cast<Role>(r));
    }
    EXPECT_EQ(pose.front, glm::dvec3(s.features.root_vector));
    EXPECT_EQ(pose.up, UpAxis::y);
}

TEST(FigurePose, AnUnmappedAnchorIsAnError) {
    Solved s = solve_frame(0);
    s.mapping.joint[static_cast<int>(Role::left_shoulder)] = -1;
    EXPECT_THROW(figure_pose(s.mapping, s.world, s.features, UpAxis::y), std::invalid_argument);
    s.mapping.joint[static_cast<int>(Role::left_shoulder)] = 999;
    EXPECT_THROW(figure_pose(s.mapping, s.world, s.features, UpAxis::y), std::invalid_argument);
}

}  // namespace
}  // namespace posesketch
