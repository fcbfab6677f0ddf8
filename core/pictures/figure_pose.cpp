#include "pictures/figure_pose.h"

#include <stdexcept>
#include <string>

namespace posesketch {

namespace {

// The joints no bone ends at: placed by the kinematics.
constexpr Role kAnchors[] = {Role::pelvis, Role::right_hip, Role::left_hip, Role::right_shoulder,
                             Role::left_shoulder};

}  // namespace

FigurePose figure_pose(const RigMapping& mapping, const std::vector<glm::dvec3>& world,
                       const BoneFrame& features, UpAxis up) {
    FigurePose pose;
    pose.up = up;
    pose.front = glm::dvec3(features.root_vector);
    for (Role role : kAnchors) {
        const int j = mapping[role];
        if (j < 0 || static_cast<std::size_t>(j) >= world.size())
            throw std::invalid_argument(std::string("figure: role ") + role_name(role) +
                                        (j < 0 ? " is not mapped" : " maps to a joint outside the skeleton"));
        pose.joints[static_cast<int>(role)] = world[j];
    }
    // In METHOD §1's order each bone starts at an anchor or at the end of an
    // earlier bone (the upper arm before the forearm, the torso before the head).
    for (int b = 0; b < kBoneCount; ++b) {
        const Bone bone = static_cast<Bone>(b);
        pose.joints[static_cast<int>(bone_to(bone))] =
            pose.joints[static_cast<int>(bone_from(bone))] + glm::dvec3(features.bones[b]);
    }
    return pose;
}

}  // namespace posesketch
