// The per-frame features of METHOD §1–2: the ten bone vectors, the root vector
// r (the body's front) and each bone's horizontal and vertical angle.
//
// Bone vectors and r are rounded to float once, here, and everything after
// (angles, keys, segments) is computed from the rounded values, so that
// re-indexing from the stored vectors gives exactly what an import gives.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "rig/rig_mapping.h"
#include "rig/roles.h"

namespace posesketch {

enum class UpAxis { y, z };
glm::dvec3 up_vector(UpAxis up);
const char* up_axis_name(UpAxis up);
// "y"/"Y" or "z"/"Z"; nullopt for anything else.
std::optional<UpAxis> up_axis_from_name(std::string_view name);

struct BoneFrame {
    std::array<glm::vec3, kBoneCount> bones;  // world space, joint to joint
    glm::vec3 root_vector;                    // unit, on the ground plane
};

// previous_root: r of the frame before, used when the hips give no direction
// (coincident hips, or a hip line along the up axis). Pass nullptr on frame 0;
// the fallback is then the direction a rest-pose performer faces in that
// convention: +Z for Y-up, -Y for Z-up (a Y-up scene turned +90° about X, as
// Blender and 3ds Max import one; left stays +X). Throws std::invalid_argument
// when a role the bones need is unmapped or outside world.
BoneFrame extract_bone_frame(const RigMapping& mapping, const std::vector<glm::dvec3>& world,
                             UpAxis up, const glm::vec3* previous_root);

struct BoneAngles {
    std::array<double, kBoneCount> horizontal_deg;  // θ in [0, 360)
    std::array<double, kBoneCount> vertical_deg;    // φ in [0, 180]
};

// θ: from r' to v' counter-clockwise seen from above (toward the performer's
// left); φ: angle between v and up. A bone of zero length gets θ = 0, φ = 0.
BoneAngles compute_angles(const BoneFrame& frame, UpAxis up);

}  // namespace posesketch
