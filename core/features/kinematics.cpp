#include "features/kinematics.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace posesketch {

namespace {

constexpr double kRadiansPerDegree = 0.017453292519943295769236907684886;

constexpr double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

// sin and cos are read from a table every 1/64 turn (5.625°) and corrected
// by the angle-sum formulas for the remainder, |x| <= 2.8125° = 0.0491 rad,
// on which short Taylor series are exact to the last bit (the first omitted
// terms, x^9/9! and x^10/10!, are below 1e-16 relative). This is about twice
// as fast as the same accuracy from one longer series over a quarter turn.
constexpr int kTableSteps = 64;
constexpr double kTableStepDegrees = 360.0 / kTableSteps;

struct SinCosTable {
    double sine[kTableSteps];
    double cosine[kTableSteps];
    SinCosTable() {
        const int quarter = kTableSteps / 4;
        for (int k = 0; k < quarter; ++k) {
            const double a = k * kTableStepDegrees * kRadiansPerDegree;
            sine[k] = std::sin(a);
            cosine[k] = std::cos(a);
        }
        // The other quarters by exact symmetry, so that multiples of 90°
        // give exact 0 and ±1 (std::sin(π) is 1.2e-16, not 0).
        for (int k = quarter; k < kTableSteps; ++k) {
            sine[k] = cosine[k - quarter];
            cosine[k] = -sine[k - quarter];
        }
    }
};

const SinCosTable& sincos_table() {
    static const SinCosTable table;
    return table;
}

// Beyond this the exact reduction below no longer holds; no real clip gets
// there, and such angles (and NaN, ±inf) take the library path.
constexpr double kExactReductionLimit = 1e12;

// Adding then subtracting 1.5 * 2^52 rounds a double of magnitude below 2^51
// to the nearest integer (ties to even) and leaves that integer, in two's
// complement, in the low bits of the sum's mantissa.
constexpr double kRoundingShift = 6755399441055744.0;

inline std::uint32_t low_bits_of(double d) {
    std::uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return static_cast<std::uint32_t>(u);
}

// Without branches, so that a batch of them pipelines. Angles at or beyond
// the limit come out as garbage here and are flagged for the slow path.
inline void sincos_in_range(const SinCosTable& table, double degrees, double& sine, double& cosine,
                            bool& out_of_range) {
    const bool in_range = std::abs(degrees) < kExactReductionLimit;
    out_of_range = !in_range;
    const double d = in_range ? degrees : 0.0;
    const double shifted = d * (1.0 / kTableStepDegrees) + kRoundingShift;
    const double steps = shifted - kRoundingShift;
    const std::uint32_t k = low_bits_of(shifted) & (kTableSteps - 1);
    // d - 5.625 steps is exact: 5.625 steps is a multiple of 1/8, hence of
    // the ulp of d below the limit, and the difference is smaller than d.
    // Only the conversion to radians rounds.
    const double x = (d - kTableStepDegrees * steps) * kRadiansPerDegree;
    const double x2 = x * x;
    const double sx =
        x - x * x2 * (1.0 / factorial(3) - x2 * (1.0 / factorial(5) - x2 * (1.0 / factorial(7))));
    const double cx =
        1.0 - x2 * (1.0 / factorial(2) -
                    x2 * (1.0 / factorial(4) - x2 * (1.0 / factorial(6) - x2 * (1.0 / factorial(8)))));
    sine = table.sine[k] * cx + table.cosine[k] * sx;
    cosine = table.cosine[k] * cx - table.sine[k] * sx;
}

void sincos_out_of_range(double degrees, double& sine, double& cosine) {
    if (std::isnan(degrees) || std::isinf(degrees)) {
        sine = cosine = std::numeric_limits<double>::quiet_NaN();
        return;
    }
    const double r = std::fmod(degrees, 360.0) * kRadiansPerDegree;
    sine = std::sin(r);
    cosine = std::cos(r);
}

// Right-multiplies m by the rotation about one axis. Only two columns change:
// with (i, j) the axes after it in cyclic order, col_i' = c col_i + s col_j
// and col_j' = c col_j - s col_i, which is m times the right-handed axis
// rotation. Constant column indices let the matrix stay in registers.
template <int I, int J>
[[gnu::always_inline]] inline void rotate_pair(glm::dmat3& m, double s, double c) {
    const glm::dvec3 ci = m[I];
    const glm::dvec3 cj = m[J];
    m[I] = c * ci + s * cj;
    m[J] = c * cj - s * ci;
}

// The right-handed rotation about one axis, as a matrix.
[[gnu::always_inline]] inline glm::dmat3 axis_rotation(int axis, double s, double c) {
    glm::dmat3 m(1.0);
    switch (axis) {
        case 0: m[1][1] = c; m[1][2] = s; m[2][1] = -s; m[2][2] = c; break;
        case 1: m[2][2] = c; m[2][0] = s; m[0][2] = -s; m[0][0] = c; break;
        default: m[0][0] = c; m[0][1] = s; m[1][0] = -s; m[1][1] = c; break;
    }
    return m;
}

[[gnu::always_inline]] inline void rotate_columns(glm::dmat3& m, int axis, double s, double c) {
    switch (axis) {
        case 0: rotate_pair<1, 2>(m, s, c); break;
        case 1: rotate_pair<2, 0>(m, s, c); break;
        default: rotate_pair<0, 1>(m, s, c); break;
    }
}

std::string joint_label(const Skeleton& skeleton, int j) {
    const Joint& joint = skeleton.joints[j];
    if (!joint.name.empty()) return "joint '" + joint.name + "'";
    return "joint " + std::to_string(j) + (joint.end_site ? " (End Site)" : "");
}

}  // namespace

void sincos_degrees(double degrees, double& sine, double& cosine) {
    bool out_of_range;
    sincos_in_range(sincos_table(), degrees, sine, cosine, out_of_range);
    if (out_of_range) sincos_out_of_range(degrees, sine, cosine);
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
        step.first_position = static_cast<int>(position_steps_.size());
        step.first_rotation = static_cast<int>(rotation_values_.size());
        for (std::size_t k = 0; k < joint.channels.size(); ++k) {
            const int value = joint.first_channel + static_cast<int>(k);
            const auto axis = static_cast<std::uint8_t>(channel_axis(joint.channels[k]));
            if (is_rotation(joint.channels[k])) {
                rotation_values_.push_back(value);
                rotation_axes_.push_back(axis);
                ++step.rotation_steps;
            } else {
                position_steps_.push_back({value, axis});
                ++step.position_steps;
            }
        }
        joints_.push_back(step);
    }
    sines_.assign(rotation_values_.size(), 0.0);
    cosines_.assign(rotation_values_.size(), 1.0);
    rotations_.assign(n, glm::dmat3(1.0));
}

void ForwardKinematics::solve(const double* values, std::vector<glm::dvec3>& world_positions) {
    // Every rotation's sine and cosine first, in one independent batch. Zero
    // angles are not skipped: they give exactly (0, 1), and a branch per
    // channel costs more than the arithmetic it would save.
    const std::size_t rotation_count = rotation_values_.size();
    const int* rotation_values = rotation_values_.data();
    double* sines = sines_.data();
    double* cosines = cosines_.data();
    const SinCosTable& table = sincos_table();
    bool any_out_of_range = false;
    for (std::size_t r = 0; r < rotation_count; ++r) {
        bool out;
        sincos_in_range(table, values[rotation_values[r]], sines[r], cosines[r], out);
        any_out_of_range |= out;
    }
    if (any_out_of_range)
        for (std::size_t r = 0; r < rotation_count; ++r) {
            const double d = values[rotation_values[r]];
            if (!(std::abs(d) < kExactReductionLimit)) sincos_out_of_range(d, sines[r], cosines[r]);
        }

    const std::size_t n = joints_.size();
    world_positions.resize(n);
    glm::dvec3* positions = world_positions.data();
    glm::dmat3* rotations = rotations_.data();
    const ChannelStep* position_steps = position_steps_.data();
    const std::uint8_t* axes = rotation_axes_.data();
    for (std::size_t j = 0; j < n; ++j) {
        const JointStep& joint = joints_[j];

        glm::dvec3 local = joint.offset;
        const ChannelStep* p = position_steps + joint.first_position;
        for (int k = 0; k < joint.position_steps; ++k) local[p[k].axis] += values[p[k].value];

        // The joint's own rotation first: it does not depend on the parent,
        // so only one matrix product lies on the path from root to leaf.
        glm::dmat3 own(1.0);
        const int r0 = joint.first_rotation;
        if (joint.rotation_steps > 0) {
            own = axis_rotation(axes[r0], sines[r0], cosines[r0]);
            for (int r = r0 + 1; r < r0 + joint.rotation_steps; ++r)
                rotate_columns(own, axes[r], sines[r], cosines[r]);
        }
        // Locals, stored once: the outputs are doubles like values, so
        // writing through them would force values to be reloaded.
        glm::dvec3 position;
        glm::dmat3 rotation;
        if (joint.parent < 0) {
            position = local;
            rotation = own;
        } else {
            const glm::dmat3& parent = rotations[joint.parent];
            position = positions[joint.parent] + parent * local;
            rotation = joint.rotation_steps > 0 ? parent * own : parent;
        }
        positions[j] = position;
        rotations[j] = rotation;
    }
}

}  // namespace posesketch
