#include "demo_pose.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace posesketch::demo {

namespace {

constexpr double kPi = 3.14159265358979323846;
double radians(double deg) { return deg * kPi / 180.0; }
double degrees(double rad) { return rad * 180.0 / kPi; }

// The smallest rotation taking unit vector from onto unit vector to.
glm::dmat3 swing(const glm::dvec3& from, const glm::dvec3& to) {
    const glm::dvec3 axis = glm::cross(from, to);
    const double sine = glm::length(axis);
    const double cosine = glm::dot(from, to);
    if (sine < 1e-12) {
        if (cosine > 0) return glm::dmat3(1.0);
        // Opposite: any axis perpendicular to from will do.
        glm::dvec3 other = std::abs(from.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        return rotation_about(glm::normalize(glm::cross(from, other)), 180.0);
    }
    return rotation_about(axis / sine, degrees(std::atan2(sine, cosine)));
}

// Angles (a, b, c) with R = Rz(a) Rx(b) Ry(c), the order the rig's CHANNELS
// lines list (Zrotation Xrotation Yrotation). glm indexes [column][row].
glm::dvec3 euler_zxy_deg(const glm::dmat3& r) {
    const double b = std::asin(std::clamp(r[1][2], -1.0, 1.0));
    const double a = std::atan2(-r[1][0], r[1][1]);
    const double c = std::atan2(-r[0][2], r[2][2]);
    return {degrees(a), degrees(b), degrees(c)};
}

double rounded(double v) {
    double r = std::round(v * 1e4) / 1e4;
    return r == 0.0 ? 0.0 : r;  // never "-0"
}

}  // namespace

glm::dmat3 rotation_about(const glm::dvec3& axis, double deg) {
    const double t = radians(deg);
    const double c = std::cos(t), s = std::sin(t), k = 1.0 - c;
    const double x = axis.x, y = axis.y, z = axis.z;
    // Rodrigues' formula, written by columns.
    return glm::dmat3(glm::dvec3(c + x * x * k, y * x * k + z * s, z * x * k - y * s),
                      glm::dvec3(x * y * k - z * s, c + y * y * k, z * y * k + x * s),
                      glm::dvec3(x * z * k + y * s, y * z * k - x * s, c + z * z * k));
}

glm::dmat3 rot_x(double deg) { return rotation_about({1, 0, 0}, deg); }
glm::dmat3 rot_y(double deg) { return rotation_about({0, 1, 0}, deg); }
glm::dmat3 rot_z(double deg) { return rotation_about({0, 0, 1}, deg); }

glm::dvec3 direction_deg(double theta_deg, double phi_deg) {
    const double t = radians(theta_deg), p = radians(phi_deg);
    return {std::sin(p) * std::sin(t), std::cos(p), std::sin(p) * std::cos(t)};
}

glm::dvec3 slerp_direction(const glm::dvec3& a, const glm::dvec3& b, double s) {
    const glm::dvec3 ua = glm::normalize(a), ub = glm::normalize(b);
    const double angle = std::acos(std::clamp(glm::dot(ua, ub), -1.0, 1.0));
    if (angle < 1e-9) return ua;
    const glm::dvec3 axis = glm::normalize(glm::cross(ua, ub));
    return rotation_about(axis, degrees(angle * s)) * ua;
}

glm::dvec3 hip_position(const PoseSpec& spec, bool left) {
    const DemoRig& rig = demo_rig();
    const int thigh = left ? rig.left_thigh : rig.right_thigh;
    return spec.root_position + spec.hips * rig.skeleton.joints[thigh].offset;
}

LegDirections solve_leg(const glm::dvec3& hip, const glm::dvec3& ankle, const glm::dvec3& knee_hint) {
    const DemoRig& rig = demo_rig();
    const double upper = glm::length(rig.skeleton.joints[rig.left_shin].offset);
    const double lower = glm::length(rig.skeleton.joints[rig.left_foot].offset);
    glm::dvec3 reach = ankle - hip;
    const double distance = std::clamp(glm::length(reach), std::abs(upper - lower) + 1e-6,
                                       (upper + lower) * 0.9999);
    const glm::dvec3 along = glm::normalize(reach);
    glm::dvec3 bend = knee_hint - glm::dot(knee_hint, along) * along;
    bend = glm::normalize(bend);
    // Law of cosines: the angle at the hip between the hip-ankle line and the thigh.
    const double cos_hip = (upper * upper + distance * distance - lower * lower) /
                           (2.0 * upper * distance);
    const double sin_hip = std::sqrt(std::max(0.0, 1.0 - cos_hip * cos_hip));
    const glm::dvec3 knee = hip + upper * (cos_hip * along + sin_hip * bend);
    const glm::dvec3 foot = hip + distance * along;
    return {glm::normalize(knee - hip), glm::normalize(foot - knee)};
}

std::vector<double> pose_channels(const PoseSpec& spec) {
    const DemoRig& rig = demo_rig();
    const Skeleton& sk = rig.skeleton;
    const std::size_t n = sk.joints.size();

    std::vector<glm::dmat3> local(n, glm::dmat3(1.0));
    std::vector<const std::optional<glm::dvec3>*> aim(n, nullptr);
    local[rig.hips] = spec.hips;
    local[rig.spine] = spec.spine;
    local[rig.chest] = spec.chest;
    local[rig.neck] = spec.neck;
    local[rig.head] = spec.head;
    aim[rig.left_upper_arm] = &spec.left_upper_arm;
    aim[rig.left_forearm] = &spec.left_forearm;
    aim[rig.right_upper_arm] = &spec.right_upper_arm;
    aim[rig.right_forearm] = &spec.right_forearm;
    aim[rig.left_thigh] = &spec.left_thigh;
    aim[rig.left_shin] = &spec.left_shin;
    aim[rig.left_foot] = &spec.left_foot;
    aim[rig.right_thigh] = &spec.right_thigh;
    aim[rig.right_shin] = &spec.right_shin;
    aim[rig.right_foot] = &spec.right_foot;

    // A bone's rest direction is its first child's offset, in the joint's frame.
    std::vector<int> first_child(n, -1);
    for (std::size_t j = n; j-- > 0;)
        if (sk.joints[j].parent >= 0) first_child[sk.joints[j].parent] = static_cast<int>(j);

    // Joints come parent first, so one pass sees every parent's world rotation.
    std::vector<glm::dmat3> world(n);
    for (std::size_t j = 0; j < n; ++j) {
        const int parent = sk.joints[j].parent;
        const glm::dmat3 parent_world = parent >= 0 ? world[parent] : glm::dmat3(1.0);
        if (aim[j] && aim[j]->has_value() && first_child[j] >= 0) {
            const glm::dvec3 rest = glm::normalize(sk.joints[first_child[j]].offset);
            const glm::dmat3 target =
                swing(parent_world * rest, glm::normalize(**aim[j])) * parent_world;
            local[j] = glm::transpose(parent_world) * target;
        }
        world[j] = parent_world * local[j];
    }

    std::vector<double> row;
    row.reserve(sk.channel_count);
    for (std::size_t j = 0; j < n; ++j) {
        if (sk.joints[j].channels.empty()) continue;
        if (sk.joints[j].parent < 0)
            for (int axis = 0; axis < 3; ++axis) row.push_back(rounded(spec.root_position[axis]));
        const glm::dvec3 euler = euler_zxy_deg(local[j]);
        for (int axis = 0; axis < 3; ++axis) row.push_back(rounded(euler[axis]));
    }
    return row;
}

}  // namespace posesketch::demo
