// One frame of a demo clip, described the way an animator thinks about it
// (where the hips are, how the spine bends, which way each limb bone points)
// and turned into the rig's local joint rotations and a BVH channel row.
#pragma once

#include <optional>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "demo_rig.h"

namespace posesketch::demo {

// Rotation of deg degrees about a unit axis (right-handed).
glm::dmat3 rotation_about(const glm::dvec3& axis, double deg);
glm::dmat3 rot_x(double deg);
glm::dmat3 rot_y(double deg);
glm::dmat3 rot_z(double deg);

// A direction given by METHOD §2's angles for a performer facing +Z with Y up:
// theta counter-clockwise from the front seen from above (90 = their left),
// phi from straight up.
glm::dvec3 direction_deg(double theta_deg, double phi_deg);

// Unit direction from a to b, spherically interpolated by s in [0, 1]; a and b
// must not be opposite.
glm::dvec3 slerp_direction(const glm::dvec3& a, const glm::dvec3& b, double s);

struct PoseSpec {
    glm::dvec3 root_position{0.0, kStandingHipsHeight, 0.0};
    // Local rotations of the trunk joints (identity = the rest pose).
    glm::dmat3 hips{1.0}, spine{1.0}, chest{1.0}, neck{1.0}, head{1.0};
    // World directions of limb bones, each from its joint toward the next one.
    // A bone left unset keeps its rest orientation relative to its parent.
    std::optional<glm::dvec3> left_upper_arm, left_forearm, right_upper_arm, right_forearm;
    std::optional<glm::dvec3> left_thigh, left_shin, left_foot;
    std::optional<glm::dvec3> right_thigh, right_shin, right_foot;
};

// World position of a hip joint (the top of a thigh) for this spec's root.
glm::dvec3 hip_position(const PoseSpec& spec, bool left);

// Two-bone leg: given the hip position and where the ankle must be, the thigh
// and shin directions with the knee bent toward knee_hint. An ankle out of
// reach is pulled in to a nearly straight leg.
struct LegDirections {
    glm::dvec3 thigh, shin;
};
LegDirections solve_leg(const glm::dvec3& hip, const glm::dvec3& ankle, const glm::dvec3& knee_hint);

// The channel row of the rig's skeleton for this pose, every value rounded to
// 1e-4 (degrees or centimetres) so the text written is short and identical on
// every machine that rounds the same way.
std::vector<double> pose_channels(const PoseSpec& spec);

}  // namespace posesketch::demo
