// Where a figure is seen from, and its joints on that picture plane.
//
// METHOD §7: a view ψ (degrees about the up axis, counter-clockwise seen from
// above, that is toward the performer's left) reads a point p as
// x = cos ψ · left − sin ψ · forward, y = up, with forward = r and
// left = up × r (§2). ψ = 0 is the frontal plane a drawing lives in (§4; the
// same axes as frontal_projection.h, so the figure faces the viewer and its
// left side is on the viewer's right); ψ = 90 is seen from the performer's
// left, who then faces the viewer's left; ψ = 180 from behind. The view from
// above keeps x = left and reads y = −forward: the camera of the front view
// swung up over the head, so the performer faces the bottom of the picture.
#pragma once

#include <array>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "features/body_frame.h"
#include "pictures/figure_pose.h"
#include "query/sketch.h"

namespace posesketch {

struct View {
    bool from_above = false;
    double degrees = 0.0;  // ψ, when not from above

    static View front() { return {}; }
    static View side() { return {false, 90.0}; }
    static View top() { return {true, 0.0}; }
};

// "front", "side", "top", or the degrees ("30").
std::string view_name(const View& view);

class ViewPlane {
public:
    // front: the body's front r (flattened onto the ground plane first).
    ViewPlane(const glm::dvec3& front, UpAxis up, const View& view);

    // x to the viewer's right, y up the picture.
    glm::dvec2 project(const glm::dvec3& p) const;
    // How far toward the viewer: larger is nearer.
    double depth(const glm::dvec3& p) const;

private:
    glm::dvec3 x_, y_, toward_;
};

// A figure on a view's plane, the pelvis at the origin.
struct ProjectedFigure {
    Sketch joints;                        // every role set
    std::array<double, kRoleCount> depth;  // toward the viewer, from the pelvis
    glm::dvec2 pelvis;                    // where the pelvis itself projects
};

ProjectedFigure project_figure(const FigurePose& pose, const View& view);

}  // namespace posesketch
