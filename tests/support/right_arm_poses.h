// Poses worked by hand for the query tests (view_score, length_fit): a Y-up
// performer facing +Z, so that its left is +X (left = up × forward), with only
// its right arm drawn, or held, in chosen directions.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "features/body_frame.h"
#include "query/sketch.h"

namespace posesketch::testing {

// The right arm drawn from a shoulder at the origin: the upper arm and the forearm as given.
inline Sketch right_arm_drawn(glm::dvec2 upper, glm::dvec2 fore) {
    Sketch s;
    s.joints[int(Role::right_shoulder)] = glm::dvec2(0, 0);
    s.joints[int(Role::right_elbow)] = upper;
    s.joints[int(Role::right_wrist)] = upper + fore;
    return s;
}

// A frame whose right arm's bones are as given, every other bone straight down.
inline BoneFrame right_arm_held(glm::vec3 upper, glm::vec3 fore) {
    BoneFrame f{};
    for (auto& b : f.bones) b = glm::vec3(0, -1, 0);
    f.bones[int(Bone::right_upper_arm)] = upper;
    f.bones[int(Bone::right_forearm)] = fore;
    f.root_vector = glm::vec3(0, 0, 1);
    return f;
}

}  // namespace posesketch::testing
