// The stick figure of one frame: the fifteen role joints (METHOD §1) in world
// space, and the body's front r, which the pictures (figure_svg.h) and
// pose_sketch draw and project.
//
// The pelvis, hips and shoulders are where forward kinematics puts their
// joints; every other role joint hangs at the end of the frame's bone vector
// from the joint before it (neck = pelvis + torso, elbow = shoulder + upper
// arm, ...). Those are the vectors the index stores, rounded to float
// (body_frame.h), so a figure's bones are exactly the bones the index keyed
// and scored, and its joints lie within float rounding (about 1e-6 of the
// figure's size) of the kinematics' positions.
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "features/body_frame.h"
#include "rig/rig_mapping.h"
#include "rig/roles.h"

namespace posesketch {

struct FigurePose {
    std::array<glm::dvec3, kRoleCount> joints;  // world space, by Role
    glm::dvec3 front{0.0, 0.0, 1.0};            // r: unit, on the ground plane
    UpAxis up = UpAxis::y;
};

// world: every joint's world position (ForwardKinematics::solve) for the
// frame whose stored features (bone vectors and r) are `features`. Throws
// std::invalid_argument when a role is unmapped or outside world.
FigurePose figure_pose(const RigMapping& mapping, const std::vector<glm::dvec3>& world,
                       const BoneFrame& features, UpAxis up);

}  // namespace posesketch
