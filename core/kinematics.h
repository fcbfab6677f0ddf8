// Forward kinematics: world position of every joint for one frame.
//
// World transform of a joint = parent world x T(OFFSET + position channels) x
// R(rotation channels multiplied in the order listed), angles in degrees, all
// in double precision. Position channels add to OFFSET (three.js's convention);
// Blender replaces OFFSET instead, which only changes where the root is.
#pragma once

#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "skeleton.h"

namespace posesketch {

class ForwardKinematics {
public:
    explicit ForwardKinematics(const Skeleton& skeleton);

    // values: one frame row (skeleton.channel_count values).
    // world_positions: resized to the joint count, filled in joint order.
    void solve(const double* values, std::vector<glm::dvec3>& world_positions);

    // World rotations of the last solve(), one per joint.
    const std::vector<glm::dmat3>& world_rotations() const { return rotations_; }

private:
    const Skeleton& skeleton_;
    std::vector<glm::dmat3> rotations_;
};

// Rotation matrix of one joint's rotation channels, in listed order.
glm::dmat3 channel_rotation(const Joint& joint, const double* values);

}  // namespace posesketch
