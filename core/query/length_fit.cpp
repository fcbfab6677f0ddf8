// How well a drawing's bone lengths fit a frame (length_fit.h).
#include "query/length_fit.h"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

namespace posesketch {

double length_mismatch(const Sketch& sketch, const BoneFrame& frame, UpAxis up_axis, double view_deg) {
    constexpr double kPi = 3.14159265358979323846;
    const glm::dvec3 up = up_axis == UpAxis::z ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    glm::dvec3 forward(frame.root_vector);
    forward -= up * glm::dot(forward, up);
    const double forward_length = glm::length(forward);
    // The fallback of a frame without a facing: the rest pose's (features/body_frame.h).
    forward = forward_length > 0.0 ? forward / forward_length
                                   : (up_axis == UpAxis::z ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1));
    const glm::dvec3 left = glm::cross(up, forward);
    // The picture plane's x of METHOD §7: cos ψ · left − sin ψ · forward.
    const double turn = view_deg * kPi / 180.0;
    const glm::dvec3 across = std::cos(turn) * left - std::sin(turn) * forward;

    std::vector<double> drawn, seen;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = sketch.bone(static_cast<Bone>(b));
        if (!d) continue;
        const glm::dvec3 v(frame.bones[b]);
        drawn.push_back(glm::length(*d));
        seen.push_back(std::hypot(glm::dot(v, across), glm::dot(v, up)));
    }
    double drawn_mean = 0.0, seen_mean = 0.0;
    for (std::size_t i = 0; i < drawn.size(); ++i) {
        drawn_mean += drawn[i];
        seen_mean += seen[i];
    }
    if (!(drawn_mean > 0.0) || !(seen_mean > 0.0)) return 0.0;
    drawn_mean /= static_cast<double>(drawn.size());
    seen_mean /= static_cast<double>(seen.size());
    double total = 0.0;
    for (std::size_t i = 0; i < drawn.size(); ++i) total += std::fabs(drawn[i] / drawn_mean - seen[i] / seen_mean);
    return total / static_cast<double>(drawn.size());
}

}  // namespace posesketch
