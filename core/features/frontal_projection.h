// The body's frontal plane of one frame (METHOD §4), where a drawing lives:
// x along left = up × r, y along up. The shape distance (query/closest_frame.h) and its
// direction cells the shape score reads (features/direction_cells.h) both project through
// here, so that the two see the same 2D bones.
#pragma once

#include <array>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "features/body_frame.h"

namespace posesketch {

class FrontalPlane {
public:
    // A stored r is already horizontal; a hand-made one is flattened first.
    FrontalPlane(const glm::vec3& root_vector, UpAxis up);

    glm::dvec2 project(const glm::vec3& v) const;

private:
    glm::dvec3 left_, up_;
};

// Each bone's projected direction in degrees, in (-180, 180], counter-clockwise
// from left (atan2 of the up and left components); NaN for a bone that
// projects to a point (it points straight at or away from the viewer).
std::array<double, kBoneCount> projected_bone_angles(const BoneFrame& frame, UpAxis up);

}  // namespace posesketch
