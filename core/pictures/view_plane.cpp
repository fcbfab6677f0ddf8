#include "pictures/view_plane.h"

#include <charconv>
#include <cmath>

#include <glm/geometric.hpp>

#include "features/kinematics.h"

namespace posesketch {

std::string view_name(const View& view) {
    if (view.from_above) return "top";
    if (view.degrees == 0.0) return "front";
    if (view.degrees == 90.0) return "side";
    char text[32];
    const auto written = std::to_chars(text, text + sizeof text, view.degrees);
    return std::string(text, written.ptr);
}

ViewPlane::ViewPlane(const glm::dvec3& front, UpAxis up, const View& view) {
    const glm::dvec3 u = up_vector(up);
    // left as FrontalPlane makes it, so that the front view's x is the
    // frontal plane's, bit for bit.
    glm::dvec3 f = front - u * glm::dot(front, u);
    glm::dvec3 left = glm::cross(u, f);
    const double length = glm::length(left);
    if (length > 0.0) left /= length;
    const glm::dvec3 forward = glm::cross(left, u);
    if (view.from_above) {
        x_ = left;
        y_ = -forward;
        toward_ = u;
        return;
    }
    // Exact at multiples of 90°: the front view's x is left itself.
    double s, c;
    sincos_degrees(view.degrees, s, c);
    x_ = c * left - s * forward;
    y_ = u;
    toward_ = c * forward + s * left;
}

glm::dvec2 ViewPlane::project(const glm::dvec3& p) const { return {glm::dot(p, x_), glm::dot(p, y_)}; }

double ViewPlane::depth(const glm::dvec3& p) const { return glm::dot(p, toward_); }

ProjectedFigure project_figure(const FigurePose& pose, const View& view) {
    const ViewPlane plane(pose.front, pose.up, view);
    const glm::dvec3 pelvis = pose.joints[static_cast<int>(Role::pelvis)];
    ProjectedFigure figure;
    figure.pelvis = plane.project(pelvis);
    for (int r = 0; r < kRoleCount; ++r) {
        const glm::dvec3 p = pose.joints[r] - pelvis;
        figure.joints.joints[r] = plane.project(p);
        figure.depth[r] = plane.depth(p);
    }
    return figure;
}

}  // namespace posesketch
