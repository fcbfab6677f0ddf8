#include "features/frontal_projection.h"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace posesketch {

namespace {
constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;
}

FrontalPlane::FrontalPlane(const glm::vec3& root_vector, UpAxis up) : up_(up_vector(up)) {
    glm::dvec3 front(root_vector);
    front -= up_ * glm::dot(front, up_);
    left_ = glm::cross(up_, front);
    const double length = glm::length(left_);
    if (length > 0.0) left_ /= length;
}

glm::dvec2 FrontalPlane::project(const glm::vec3& v) const {
    const glm::dvec3 d(v);
    return {glm::dot(d, left_), glm::dot(d, up_)};
}

std::array<double, kBoneCount> projected_bone_angles(const BoneFrame& frame, UpAxis up) {
    const FrontalPlane plane(frame.root_vector, up);
    std::array<double, kBoneCount> angles;
    for (int b = 0; b < kBoneCount; ++b) {
        const glm::dvec2 p = plane.project(frame.bones[b]);
        angles[b] = (p.x == 0.0 && p.y == 0.0) ? std::numeric_limits<double>::quiet_NaN()
                                               : std::atan2(p.y, p.x) * kDegreesPerRadian;
    }
    return angles;
}

}  // namespace posesketch
