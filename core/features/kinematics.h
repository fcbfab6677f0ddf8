// Forward kinematics: world position of every joint for one frame.
//
// World transform of a joint = parent world x T(OFFSET + position channels) x
// R(rotation channels multiplied in the order listed), angles in degrees, all
// in double precision. Position channels add to OFFSET (three.js's convention);
// Blender replaces OFFSET instead, which only changes where the root is.
// Each axis rotation is the right-handed one: Zrotation 90 turns +X into +Y.
// A joint's position channels are applied before its rotations wherever they
// appear in its CHANNELS line, and a channel listed twice applies twice.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "bvh/skeleton.h"

namespace posesketch {

class ForwardKinematics {
public:
    // Keeps no reference to skeleton. Throws std::invalid_argument when a
    // joint's parent does not come before it or its channels lie outside
    // skeleton.channel_count.
    explicit ForwardKinematics(const Skeleton& skeleton);

    // values: one frame row (skeleton.channel_count values).
    // world_positions: resized to the joint count, filled in joint order.
    // Allocates nothing once world_positions has the joint count. Uses
    // scratch space of this instance: one instance per thread.
    void solve(const double* values, std::vector<glm::dvec3>& world_positions);

    // World rotations of the last solve(), one per joint.
    const std::vector<glm::dmat3>& world_rotations() const { return rotations_; }

    int joint_count() const { return static_cast<int>(joints_.size()); }

private:
    struct ChannelStep {
        int value;          // index into the frame row
        std::uint8_t axis;  // 0, 1, 2 for X, Y, Z
    };
    struct JointStep {
        int parent;
        glm::dvec3 offset;
        int first_position;  // into position_steps_
        int first_rotation;  // into rotation_values_ / rotation_axes_
        std::uint8_t position_steps;
        std::uint8_t rotation_steps;
    };
    std::vector<JointStep> joints_;
    std::vector<ChannelStep> position_steps_;
    // Rotation channels of all joints, joint by joint in listed order.
    std::vector<int> rotation_values_;
    std::vector<std::uint8_t> rotation_axes_;
    std::vector<double> sines_, cosines_;  // per rotation channel, this frame
    std::vector<glm::dmat3> rotations_;
};

// sin and cos of an angle in degrees, within about 2 ulp. The reduction is
// done in degrees, so multiples of 90 give exact 0 and ±1 (and 0 gives exactly
// 0 and 1, so an unanimated channel rotates nothing). About three times as
// fast as std::sin + std::cos of the converted angle. solve() takes its
// angles' sines and cosines the same way, in one batch per frame.
void sincos_degrees(double degrees, double& sine, double& cosine);

}  // namespace posesketch
