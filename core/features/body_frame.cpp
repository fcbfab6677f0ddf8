#include "features/body_frame.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

namespace posesketch {

namespace {

constexpr double kDegreesPerRadian = 57.295779513082320876798154814105;

// The hip line gives no front when it is (nearly) parallel to up. Relative to
// the hip distance, so that centimetre and inch rigs behave alike; a zero hip
// distance makes both sides zero and counts as degenerate too.
constexpr double kDegenerateHipRatio = 1e-9;

// The direction a performer faces in the rest pose of each convention. BVH is
// Y-up, and its performers face +Z (left is +X). A Z-up file is, in practice,
// the same scene turned +90° about X (Blender's and 3ds Max's import of a
// Y-up file: y -> z, z -> -y), so the performer faces -Y and left stays +X.
// That is also exactly what the root-vector formula gives for hips along +X
// with up = +Z: cross(+X, +Z) = -Y.
glm::dvec3 default_front(UpAxis up) {
    return up == UpAxis::z ? glm::dvec3(0.0, -1.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0);
}

bool usable_direction(const glm::vec3& v) {
    const float len2 = v.x * v.x + v.y * v.y + v.z * v.z;
    return std::isfinite(len2) && len2 > 0.0f;
}

int checked_joint(const RigMapping& mapping, Role role, std::size_t joint_count) {
    const int j = mapping[role];
    if (j < 0 || static_cast<std::size_t>(j) >= joint_count)
        throw std::invalid_argument(std::string("bone frame: role ") + role_name(role) +
                                    (j < 0 ? " is not mapped" : " maps to a joint outside the skeleton"));
    return j;
}

double wrap_degrees_360(double deg) {
    if (deg < 0.0) deg += 360.0;
    // -tiny + 360 rounds to exactly 360, which belongs to cell 0.
    if (deg >= 360.0) deg -= 360.0;
    return deg;
}

}  // namespace

glm::dvec3 up_vector(UpAxis up) {
    return up == UpAxis::z ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
}

const char* up_axis_name(UpAxis up) { return up == UpAxis::z ? "z" : "y"; }

std::optional<UpAxis> up_axis_from_name(std::string_view name) {
    if (name == "y" || name == "Y") return UpAxis::y;
    if (name == "z" || name == "Z") return UpAxis::z;
    return std::nullopt;
}

BoneFrame extract_bone_frame(const RigMapping& mapping, const std::vector<glm::dvec3>& world,
                             UpAxis up, const glm::vec3* previous_root) {
    BoneFrame frame;
    const std::size_t n = world.size();
    for (int b = 0; b < kBoneCount; ++b) {
        const Bone bone = static_cast<Bone>(b);
        const int from = checked_joint(mapping, bone_from(bone), n);
        const int to = checked_joint(mapping, bone_to(bone), n);
        frame.bones[b] = glm::vec3(world[to] - world[from]);
    }

    const glm::dvec3 u = up_vector(up);
    const glm::dvec3 hips = world[checked_joint(mapping, Role::left_hip, n)] -
                            world[checked_joint(mapping, Role::right_hip, n)];
    glm::dvec3 front = glm::cross(hips, u);
    // cross(., up) is already horizontal; the projection only removes rounding.
    front -= u * glm::dot(front, u);
    const double front_len = glm::length(front);
    const double hips_len = glm::length(hips);
    // Written so that NaN positions also fall through to the fallback.
    if (front_len > kDegenerateHipRatio * hips_len && std::isfinite(front_len)) {
        frame.root_vector = glm::vec3(front / front_len);
    } else if (previous_root && usable_direction(*previous_root)) {
        frame.root_vector = *previous_root;
    } else {
        frame.root_vector = glm::vec3(default_front(up));
    }
    return frame;
}

BoneAngles compute_angles(const BoneFrame& frame, UpAxis up) {
    const glm::dvec3 u = up_vector(up);
    glm::dvec3 front = glm::dvec3(frame.root_vector);
    front -= u * glm::dot(front, u);
    const double front_len = glm::length(front);
    // A stored root vector is unit and horizontal; anything else (a hand-made
    // frame) is projected, and a vertical or zero one falls back like the hips.
    front = (front_len > 0.0 && std::isfinite(front_len)) ? front / front_len : default_front(up);
    const glm::dvec3 left = glm::cross(u, front);

    BoneAngles angles;
    for (int b = 0; b < kBoneCount; ++b) {
        const glm::dvec3 v(frame.bones[b]);
        const double along_up = glm::dot(v, u);
        const double across_up = glm::length(glm::cross(v, u));
        if (along_up == 0.0 && across_up == 0.0) {
            angles.horizontal_deg[b] = 0.0;
            angles.vertical_deg[b] = 0.0;
            continue;
        }
        // front and left are horizontal, so these are the ground projection's
        // coordinates; a vertical bone gives atan2(0, 0) = 0.
        const double theta = std::atan2(glm::dot(v, left), glm::dot(v, front)) * kDegreesPerRadian;
        angles.horizontal_deg[b] = wrap_degrees_360(theta);
        // atan2 of both components stays accurate near the poles, where acos
        // of the normalized dot loses half the digits.
        angles.vertical_deg[b] = std::atan2(across_up, along_up) * kDegreesPerRadian;
    }
    return angles;
}

}  // namespace posesketch
