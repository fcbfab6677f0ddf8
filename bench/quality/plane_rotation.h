// Turning a direction in the drawing plane, as a drawn line is jittered and as
// the boundary scan turns it.
#pragma once

#include <cmath>

#include <glm/vec2.hpp>

namespace posesketch::quality {

inline constexpr double kPi = 3.14159265358979323846;

// v turned counter-clockwise by deg degrees.
inline glm::dvec2 rotate(const glm::dvec2& v, double deg) {
    const double c = std::cos(deg * kPi / 180.0), s = std::sin(deg * kPi / 180.0);
    return {c * v.x - s * v.y, s * v.x + c * v.y};
}

}  // namespace posesketch::quality
