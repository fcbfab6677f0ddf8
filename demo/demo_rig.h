// The demo clips' rig: a plain human skeleton named the way MotionBuilder-style
// exporters name it (Hips, Spine, Chest, LeftShoulder as the clavicle, LeftArm
// as the upper arm, LeftUpLeg/LeftLeg/LeftFoot/LeftToeBase), Y up, facing +Z,
// in centimetres. Its rest pose is a T-pose, so the offsets alone show which
// way every bone points.
#pragma once

#include "bvh/skeleton.h"

namespace posesketch::demo {

struct DemoRig {
    Skeleton skeleton;
    // Joint indices the motions pose directly.
    int hips, spine, chest, neck, head;
    int left_clavicle, left_upper_arm, left_forearm, left_hand;
    int right_clavicle, right_upper_arm, right_forearm, right_hand;
    int left_thigh, left_shin, left_foot, left_toe;
    int right_thigh, right_shin, right_foot, right_toe;
};

const DemoRig& demo_rig();

// Height of the Hips joint above the ground when standing with straight legs.
constexpr double kStandingHipsHeight = 95.0;

}  // namespace posesketch::demo
