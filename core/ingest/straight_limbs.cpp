#include "ingest/straight_limbs.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

namespace posesketch {

namespace {

// The limbs are the first four parts; each part's two bones run from its top
// joint through its middle joint to its end joint.
constexpr int kLimbCount = 4;

const char* limb_text(int limb) {
    static const char* const kNames[kLimbCount] = {"right arm", "left arm", "right leg", "left leg"};
    return kNames[limb];
}

std::string joint_text(const Skeleton& skeleton, const RigMapping& mapping, Role role) {
    const int j = mapping[role];
    const std::string name =
        j >= 0 && static_cast<std::size_t>(j) < skeleton.joints.size() ? skeleton.joints[j].name : "?";
    return std::string(role_name(role)) + " '" + name + "'";
}

}  // namespace

void StraightLimbCheck::add_frame(const BoneFrame& frame) {
    static const double kMaxSine = std::sin(kMaxAngleDeg * 3.14159265358979323846 / 180.0);
    for (int limb = 0; limb < kLimbCount; ++limb) {
        const auto bones = part_bones(static_cast<Part>(limb));
        const glm::dvec3 a(frame.bones[static_cast<int>(bones[0])]);
        const glm::dvec3 b(frame.bones[static_cast<int>(bones[1])]);
        // Within the angle: pointing the same way, and the sine of the angle
        // between them under the limit. A bone of no length is not straight.
        const double lengths = glm::length(a) * glm::length(b);
        if (glm::dot(a, b) > 0.0 && glm::length(glm::cross(a, b)) < kMaxSine * lengths) ++straight_[limb];
    }
    ++frames_;
}

void StraightLimbCheck::report(const Skeleton& skeleton, const RigMapping& mapping,
                               std::vector<ClipWarning>& warnings) const {
    if (frames_ < kMinFrames) return;
    for (int limb = 0; limb < kLimbCount; ++limb) {
        if (static_cast<double>(straight_[limb]) < kMinShare * static_cast<double>(frames_)) continue;
        const auto bones = part_bones(static_cast<Part>(limb));
        const bool arm = limb < 2;
        warnings.push_back(
            {WarningKind::straight_limb, 0,
             std::string(limb_text(limb)) + ": " + bone_name(bones[0]) + " and " + bone_name(bones[1]) +
                 " in line (within 0.5°) in " + std::to_string(straight_[limb]) + " of " + std::to_string(frames_) +
                 " frames, but no real " + (arm ? "elbow" : "knee") +
                 " stays straight through a take: check the rig mapping (" +
                 joint_text(skeleton, mapping, bone_from(bones[0])) + ", " +
                 joint_text(skeleton, mapping, bone_to(bones[0])) + ", " +
                 joint_text(skeleton, mapping, bone_to(bones[1])) + ") or give the roles"});
    }
}

}  // namespace posesketch
