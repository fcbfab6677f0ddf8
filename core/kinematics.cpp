#include "kinematics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace posesketch {

namespace {

constexpr double kRadiansPerDegree = 0.017453292519943295769236907684886;

// Taylor coefficients 1/n!; on |x| <= π/4 the first omitted terms (x^17/17!
// for sine, x^18/18! for cosine) are below 5e-17, i.e. under half an ulp.
constexpr double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

inline double sin_reduced(double x) {
    const double x2 = x * x;
    double p = 1.0 / factorial(15);
    p = p * -x2 + 1.0 / factorial(13);
    p = p * -x2 + 1.0 / factorial(11);
    p = p * -x2 + 1.0 / factorial(9);
    p = p * -x2 + 1.0 / factorial(7);
    p = p * -x2 + 1.0 / factorial(5);
    p = p * -x2 + 1.0 / factorial(3);
    // x - x^3/3! + ... written as x * (1 - x2 * (...)): the leading 1 keeps x exact.
    return x - x * x2 * p;
}

inline double cos_reduced(double x) {
    const double x2 = x * x;
    double p = 1.0 / factorial(16);
    p = p * -x2 + 1.0 / factorial(14);
    p = p * -x2 + 1.0 / factorial(12);
    p = p * -x2 + 1.0 / factorial(10);
    p = p * -x2 + 1.0 / factorial(8);
    p = p * -x2 + 1.0 / factorial(6);
    p = p * -x2 + 1.0 / factorial(4);
    p = p * -x2 + 1.0 / factorial(2);
    return 1.0 - x2 * p;
}

// Beyond this the reduction below is no longer exact; no real clip gets there.
constexpr double kExactReductionLimit = 1e12;

// Right-multiplies m by the rotation of `degrees` about `axis`. Only two
// columns change: with (i, j) the axes after `axis` in cyclic order,
// col_i' = c col_i + s col_j and col_j' = c col_j - s col_i, which is m times
// the right-handed axis rotation.
inline void rotate_columns(glm::dmat3& m, int axis, double degrees) {
    double s, c;
    sincos_degrees(degrees, s, c);
    const int i = axis == 2 ? 0 : axis + 1;
    const int j = axis == 0 ? 2 : axis - 1;
    const glm::dvec3 ci = m[i];
    const glm::dvec3 cj = m[j];
    m[i] = c * ci + s * cj;
    m[j] = c * cj - s * ci;
}

std::string joint_label(const Skeleton& skeleton, int j) {
    const Joint& joint = skeleton.joints[j];
    if (!joint.name.empty()) return "joint '" + joint.name + "'";
    return "joint " + std::to_string(j) + (joint.end_site ? " (End Site)" : "");
}

}  // namespace

void sincos_degrees(double degrees, double& sine, double& cosine) {
    if (!(std::abs(degrees) < kExactReductionLimit)) {
        if (std::isnan(degrees) || std::isinf(degrees)) {
            sine = cosine = std::numeric_limits<double>::quiet_NaN();
            return;
        }
        const double r = std::fmod(degrees, 360.0) * kRadiansPerDegree;
        sine = std::sin(r);
        cosine = std::cos(r);
        return;
    }
    // degrees - 90 q is exact: 90 q is an integer, so a multiple of the ulp of
    // degrees (which is at most 1 here), and the difference is smaller than
    // degrees. Only the conversion to radians rounds.
    const double q = std::nearbyint(degrees * (1.0 / 90.0));
    const double x = (degrees - 90.0 * q) * kRadiansPerDegree;
    const double s = sin_reduced(x);
    const double c = cos_reduced(x);
    switch (static_cast<long long>(q) & 3) {
        case 0: sine = s; cosine = c; break;
        case 1: sine = c; cosine = -s; break;
        case 2: sine = -s; cosine = -c; break;
        default: sine = -c; cosine = s; break;
    }
}

ForwardKinematics::ForwardKinematics(const Skeleton& skeleton) {
    const int n = static_cast<int>(skeleton.joints.size());
    joints_.reserve(n);
    for (int j = 0; j < n; ++j) {
        const Joint& joint = skeleton.joints[j];
        if (joint.parent < -1 || joint.parent >= j)
            throw std::invalid_argument("kinematics: " + joint_label(skeleton, j) + " has parent " +
                                        std::to_string(joint.parent) +
                                        ", which does not come before it");
        const long long end = static_cast<long long>(joint.first_channel) +
                              static_cast<long long>(joint.channels.size());
        if (joint.first_channel < 0 || end > skeleton.channel_count)
            throw std::invalid_argument("kinematics: the channels of " + joint_label(skeleton, j) +
                                        " lie outside the frame row of " +
                                        std::to_string(skeleton.channel_count) + " values");
        if (joint.channels.size() > 255)
            throw std::invalid_argument("kinematics: " + joint_label(skeleton, j) +
                                        " has more than 255 channels");

        JointStep step{};
        step.parent = joint.parent;
        step.offset = joint.offset;
        step.first_step = static_cast<int>(steps_.size());
        for (std::size_t k = 0; k < joint.channels.size(); ++k)
            if (!is_rotation(joint.channels[k])) {
                steps_.push_back({joint.first_channel + static_cast<int>(k),
                                  static_cast<std::uint8_t>(channel_axis(joint.channels[k]))});
                ++step.position_steps;
            }
        for (std::size_t k = 0; k < joint.channels.size(); ++k)
            if (is_rotation(joint.channels[k])) {
                steps_.push_back({joint.first_channel + static_cast<int>(k),
                                  static_cast<std::uint8_t>(channel_axis(joint.channels[k]))});
                ++step.rotation_steps;
            }
        joints_.push_back(step);
    }
    rotations_.assign(n, glm::dmat3(1.0));
}

void ForwardKinematics::solve(const double* values, std::vector<glm::dvec3>& world_positions) {
    const std::size_t n = joints_.size();
    world_positions.resize(n);
    const ChannelStep* steps = steps_.data();
    for (std::size_t j = 0; j < n; ++j) {
        const JointStep& joint = joints_[j];
        const ChannelStep* step = steps + joint.first_step;

        glm::dvec3 local = joint.offset;
        for (int k = 0; k < joint.position_steps; ++k, ++step) local[step->axis] += values[step->value];

        glm::dmat3& rotation = rotations_[j];
        if (joint.parent < 0) {
            world_positions[j] = local;
            rotation = glm::dmat3(1.0);
        } else {
            const glm::dmat3& parent_rotation = rotations_[joint.parent];
            world_positions[j] = world_positions[joint.parent] + parent_rotation * local;
            rotation = parent_rotation;
        }
        for (int k = 0; k < joint.rotation_steps; ++k, ++step) {
            const double angle = values[step->value];
            // Exactly zero is common (unanimated axes, rest frames) and the
            // identity needs no work.
            if (angle != 0.0) rotate_columns(rotation, step->axis, angle);
        }
    }
}

glm::dmat3 channel_rotation(const Joint& joint, const double* values) {
    glm::dmat3 m(1.0);
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
        if (!is_rotation(joint.channels[k])) continue;
        const double angle = values[joint.first_channel + static_cast<int>(k)];
        if (angle != 0.0) rotate_columns(m, channel_axis(joint.channels[k]), angle);
    }
    return m;
}

}  // namespace posesketch
