// Turns a real frame into the stick figure a person would draw of it: each of
// the ten bones projected on the body's frontal plane (METHOD §4: x = the left
// component, y = the up component, the figure facing the viewer), drawn with
// lengths that are not the performer's, rotated by a little angular jitter,
// and chained from the pelvis outward into 2D joint positions.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "deterministic_random.h"
#include "features/body_frame.h"
#include "query/sketch.h"
#include "rig/roles.h"

namespace posesketch::quality {

// What a drawing of one frame needs: the frame's features exactly as the index
// holds them, plus the links the ten bones leave out (neck to the shoulders,
// pelvis to the hips). The links only place the limbs on the paper; no key or
// score reads them.
struct DrawablePose {
    BoneFrame frame;
    glm::vec3 neck_to_right_shoulder{0.0f};
    glm::vec3 neck_to_left_shoulder{0.0f};
    glm::vec3 pelvis_to_right_hip{0.0f};
    glm::vec3 pelvis_to_left_hip{0.0f};
};

// The viewer's plane: unit left and up axes of the body's frontal plane.
struct FrontalView {
    glm::dvec3 left;
    glm::dvec3 up;
};

// The frontal plane of a frame (left = up × r).
FrontalView frontal_view(const glm::vec3& root_vector, UpAxis up);

// v turned by turn_deg about the up axis, counter-clockwise seen from above
// (a positive turn brings the performer's right side toward the viewer).
glm::dvec3 turn_about_up(const glm::dvec3& v, UpAxis up, double turn_deg);

// (left component, up component) of v.
glm::dvec2 project(const FrontalView& view, const glm::dvec3& v);

struct DrawingStyle {
    // Each drawn bone's length is its projected length times a factor drawn
    // uniformly from [length_min, length_max].
    double length_min = 0.6;
    double length_max = 1.4;
    // Each drawn bone is rotated by an angle drawn uniformly from
    // [-jitter_deg, jitter_deg], or, with normal_jitter, from a normal
    // distribution of mean 0 and standard deviation jitter_deg.
    double jitter_deg = 0.0;
    bool normal_jitter = false;
    // The body is turned by this angle about the up axis before it is
    // projected on the (unturned) frontal plane: a drawing seen from the side.
    double turn_deg = 0.0;
};

// A bone whose projection is shorter than this fraction of its 3D length
// points within about 5.7 degrees of the line of sight: nobody can draw its
// direction, so such frames are not used as queries.
constexpr double kMinProjectedFraction = 0.1;

// Whether every bone of the pose, turned by turn_deg, projects to at least
// kMinProjectedFraction of its length (and no bone has zero length).
bool drawable(const DrawablePose& pose, UpAxis up, double turn_deg);

// The frame's ten bones projected on its frontal plane after the turn, in
// Bone order: the exact figure a drawing approximates.
std::array<glm::dvec2, kBoneCount> frontal_projection(const BoneFrame& frame, UpAxis up,
                                                      double turn_deg);

struct DrawnQuery {
    std::string joints_json;  // {"pelvis": [x, y], ...}, y up, every number exact
    Sketch sketch;            // joints_json parsed by parse_sketch_json
};

// Draws the pose. The figure is scaled so that the performer's 3D torso would
// be 100 units long and the pelvis sits at (0, 0). Random numbers are taken
// from random in a fixed order (per line, pelvis outward: length factor, then
// jitter), so one seed gives one drawing. Returns nullopt when the pose is not drawable.
std::optional<DrawnQuery> draw_query(const DrawablePose& pose, UpAxis up, const DrawingStyle& style,
                                     DeterministicRandom& random);

}  // namespace posesketch::quality
