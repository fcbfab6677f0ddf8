#include "features/body_frame.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * 180.0 / kPi; }

// A skeleton whose joint i plays role i, so world positions can be given per role.
RigMapping identity_mapping() {
    RigMapping m;
    for (int i = 0; i < kRoleCount; ++i) m.joint[i] = i;
    return m;
}

// A performer standing at `origin`, facing `front` (horizontal, unit), with
// `up` the world up. Every bone is given in the performer's own coordinates
// (forward, left, up) so the expected angles can be read off directly.
struct Performer {
    glm::dvec3 up;
    glm::dvec3 front;
    glm::dvec3 left;  // the performer's left: cross(up, front)
    glm::dvec3 origin{10.0, -3.0, 7.0};

    Performer(glm::dvec3 up_axis, glm::dvec3 facing)
        : up(up_axis), front(glm::normalize(facing)), left(glm::cross(up_axis, front)) {}

    glm::dvec3 local(double forward, double leftward, double upward) const {
        return forward * front + leftward * left + upward * up;
    }

    // A neutral pose: arms hanging, legs straight, hips 20 units apart.
    std::vector<glm::dvec3> pose() const {
        std::vector<glm::dvec3> w(kRoleCount);
        auto at = [&](Role r) -> glm::dvec3& { return w[static_cast<int>(r)]; };
        at(Role::pelvis) = origin;
        at(Role::neck) = origin + local(0, 0, 50);
        at(Role::head) = origin + local(0, 0, 65);
        at(Role::left_shoulder) = origin + local(0, 20, 45);
        at(Role::left_elbow) = at(Role::left_shoulder) + local(0, 0, -30);
        at(Role::left_wrist) = at(Role::left_elbow) + local(0, 0, -25);
        at(Role::right_shoulder) = origin + local(0, -20, 45);
        at(Role::right_elbow) = at(Role::right_shoulder) + local(0, 0, -30);
        at(Role::right_wrist) = at(Role::right_elbow) + local(0, 0, -25);
        at(Role::left_hip) = origin + local(0, 10, 0);
        at(Role::left_knee) = at(Role::left_hip) + local(0, 0, -45);
        at(Role::left_ankle) = at(Role::left_knee) + local(0, 0, -45);
        at(Role::right_hip) = origin + local(0, -10, 0);
        at(Role::right_knee) = at(Role::right_hip) + local(0, 0, -45);
        at(Role::right_ankle) = at(Role::right_knee) + local(0, 0, -45);
        return w;
    }
};

void point_right_forearm(std::vector<glm::dvec3>& w, const Performer& p, double f, double l, double u) {
    w[static_cast<int>(Role::right_wrist)] = w[static_cast<int>(Role::right_elbow)] + p.local(f, l, u);
}

struct Facing {
    const char* name;
    UpAxis up;
    glm::dvec3 front;
};

std::vector<Facing> facings() {
    const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
    return {
        {"Y-up facing +Z", UpAxis::y, {0, 0, 1}},   {"Y-up facing +X", UpAxis::y, {1, 0, 0}},
        {"Y-up facing -Z", UpAxis::y, {0, 0, -1}},  {"Y-up facing 30deg", UpAxis::y, {s, 0, c}},
        {"Z-up facing -Y", UpAxis::z, {0, -1, 0}},  {"Z-up facing +X", UpAxis::z, {1, 0, 0}},
        {"Z-up facing +Y", UpAxis::z, {0, 1, 0}},   {"Z-up facing 30deg", UpAxis::z, {s, -c, 0}},
    };
}

TEST(UpAxis, VectorsAndNames) {
    EXPECT_EQ(up_vector(UpAxis::y), glm::dvec3(0, 1, 0));
    EXPECT_EQ(up_vector(UpAxis::z), glm::dvec3(0, 0, 1));
    EXPECT_STREQ(up_axis_name(UpAxis::y), "y");
    EXPECT_STREQ(up_axis_name(UpAxis::z), "z");
    EXPECT_EQ(up_axis_from_name("z"), UpAxis::z);
    EXPECT_EQ(up_axis_from_name("Y"), UpAxis::y);
    EXPECT_FALSE(up_axis_from_name("x").has_value());
    EXPECT_FALSE(up_axis_from_name("").has_value());
}

TEST(RootVector, StandingYUpFacingPlusZIsPlusZ) {
    // METHOD §2: facing +Z with +Y up, the performer's left is +X.
    Performer p({0, 1, 0}, {0, 0, 1});
    EXPECT_EQ(p.left, glm::dvec3(1, 0, 0));
    const BoneFrame f = extract_bone_frame(identity_mapping(), p.pose(), UpAxis::y, nullptr);
    EXPECT_EQ(f.root_vector, glm::vec3(0, 0, 1));
}

TEST(RootVector, FollowsTheFacingAndIgnoresHipTilt) {
    for (const Facing& fc : facings()) {
        Performer p(up_vector(fc.up), fc.front);
        auto w = p.pose();
        // Lift the left hip and push it forward: the front stays horizontal
        // and turns by the hip line's horizontal rotation only.
        w[static_cast<int>(Role::left_hip)] += p.local(0, 0, 7);
        const BoneFrame f = extract_bone_frame(identity_mapping(), w, fc.up, nullptr);
        const glm::dvec3 r(f.root_vector);
        EXPECT_NEAR(glm::dot(r, p.up), 0.0, 1e-7) << fc.name;
        EXPECT_NEAR(glm::length(r), 1.0, 1e-7) << fc.name;
        EXPECT_NEAR(glm::dot(r, p.front), 1.0, 1e-7) << fc.name;
    }
}

TEST(RootVector, TurnedHipsTurnTheFront) {
    Performer p({0, 1, 0}, {0, 0, 1});
    auto w = p.pose();
    // Hips rotated 30° toward the left about up: left hip moves back.
    const double a = kPi / 6;
    w[static_cast<int>(Role::left_hip)] = p.origin + glm::dvec3(10 * std::cos(a), 0, -10 * std::sin(a));
    w[static_cast<int>(Role::right_hip)] = p.origin - glm::dvec3(10 * std::cos(a), 0, -10 * std::sin(a));
    const BoneFrame f = extract_bone_frame(identity_mapping(), w, UpAxis::y, nullptr);
    // The front turned from +Z toward +X (the performer's original left).
    EXPECT_NEAR(f.root_vector.x, std::sin(a), 1e-7);
    EXPECT_NEAR(f.root_vector.y, 0.0, 1e-7);
    EXPECT_NEAR(f.root_vector.z, std::cos(a), 1e-7);
}

TEST(RootVector, DegenerateHipsUsePreviousThenDefault) {
    for (UpAxis up : {UpAxis::y, UpAxis::z}) {
        Performer p(up_vector(up), up == UpAxis::y ? glm::dvec3(1, 0, 0) : glm::dvec3(1, 0, 0));
        auto coincident = p.pose();
        coincident[static_cast<int>(Role::left_hip)] = coincident[static_cast<int>(Role::right_hip)];
        auto vertical = p.pose();
        vertical[static_cast<int>(Role::left_hip)] =
            vertical[static_cast<int>(Role::right_hip)] + p.local(0, 0, 20);
        const glm::vec3 previous(0.6f, 0.0f, -0.8f);
        for (const auto* w : {&coincident, &vertical}) {
            const BoneFrame with_prev = extract_bone_frame(identity_mapping(), *w, up, &previous);
            EXPECT_EQ(with_prev.root_vector, previous);
            const BoneFrame without = extract_bone_frame(identity_mapping(), *w, up, nullptr);
            // Y-up: +Z; Z-up: -Y (documented in body_frame.h).
            EXPECT_EQ(without.root_vector,
                      up == UpAxis::y ? glm::vec3(0, 0, 1) : glm::vec3(0, -1, 0));
        }
    }
}

TEST(RootVector, ZUpDefaultMatchesTheFormulaForARestPose) {
    // A Y-up rest pose (left +X, facing +Z) turned +90° about X: y -> z, z -> -y.
    // Its computed front must equal the Z-up fallback, so a clip does not jump
    // between the two when its hips briefly degenerate.
    Performer p({0, 0, 1}, {0, -1, 0});
    EXPECT_EQ(p.left, glm::dvec3(1, 0, 0));
    const BoneFrame f = extract_bone_frame(identity_mapping(), p.pose(), UpAxis::z, nullptr);
    auto w = p.pose();
    w[static_cast<int>(Role::left_hip)] = w[static_cast<int>(Role::right_hip)];
    const BoneFrame d = extract_bone_frame(identity_mapping(), w, UpAxis::z, nullptr);
    EXPECT_EQ(f.root_vector, d.root_vector);
}

TEST(BoneVectors, AreJointDifferencesRoundedToFloat) {
    Performer p({0, 1, 0}, {0, 0, 1});
    auto w = p.pose();
    w[static_cast<int>(Role::right_elbow)] += glm::dvec3(0.1234567890123, -1e-9, 3.3);
    const BoneFrame f = extract_bone_frame(identity_mapping(), w, UpAxis::y, nullptr);
    const int from[kBoneCount] = {3, 4, 6, 7, 9, 10, 12, 13, 0, 1};
    const int to[kBoneCount] = {4, 5, 7, 8, 10, 11, 13, 14, 1, 2};
    for (int b = 0; b < kBoneCount; ++b) {
        const glm::dvec3 d = w[to[b]] - w[from[b]];
        EXPECT_EQ(f.bones[b], glm::vec3(static_cast<float>(d.x), static_cast<float>(d.y),
                                        static_cast<float>(d.z)))
            << b;
    }
}

TEST(BoneVectors, UsesTheMappingNotTheJointOrder) {
    // Roles spread over a larger skeleton in shuffled order.
    Performer p({0, 1, 0}, {0, 0, 1});
    const auto pose = p.pose();
    std::vector<glm::dvec3> w(40, glm::dvec3(1e6));
    RigMapping m;
    for (int i = 0; i < kRoleCount; ++i) {
        m.joint[i] = 39 - 2 * i;
        w[39 - 2 * i] = pose[i];
    }
    const BoneFrame a = extract_bone_frame(m, w, UpAxis::y, nullptr);
    const BoneFrame b = extract_bone_frame(identity_mapping(), pose, UpAxis::y, nullptr);
    EXPECT_EQ(a.root_vector, b.root_vector);
    for (int i = 0; i < kBoneCount; ++i) EXPECT_EQ(a.bones[i], b.bones[i]);
}

TEST(BoneVectors, UnmappedRoleIsAnError) {
    Performer p({0, 1, 0}, {0, 0, 1});
    RigMapping m = identity_mapping();
    m.joint[static_cast<int>(Role::left_knee)] = -1;
    try {
        extract_bone_frame(m, p.pose(), UpAxis::y, nullptr);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("left_knee"), std::string::npos) << e.what();
    }
    m = identity_mapping();
    m.joint[static_cast<int>(Role::head)] = 15;  // one past the world array
    EXPECT_THROW(extract_bone_frame(m, p.pose(), UpAxis::y, nullptr), std::invalid_argument);
}

// Hand-worked: the right forearm pointing in the six body directions, for
// every facing and both up axes.
TEST(Angles, SixDirectionsForEveryFacing) {
    struct Case {
        const char* what;
        double f, l, u;
        double theta, phi;
    };
    const Case cases[] = {
        {"left", 0, 1, 0, 90, 90},     {"right", 0, -1, 0, 270, 90},
        {"forward", 1, 0, 0, 0, 90},   {"back", -1, 0, 0, 180, 90},
        {"up", 0, 0, 1, 0, 0},         {"down", 0, 0, -1, 0, 180},
        {"front-left, raised", 1, 1, std::sqrt(2.0), 45, 45},
        {"back-right, lowered", -1, -1, -std::sqrt(2.0), 225, 135},
        {"front-right", 1, -1, 0, 315, 90},
        {"back-left", -1, 1, 0, 135, 90},
    };
    for (const Facing& fc : facings()) {
        Performer p(up_vector(fc.up), fc.front);
        for (const Case& c : cases) {
            auto w = p.pose();
            point_right_forearm(w, p, 25 * c.f, 25 * c.l, 25 * c.u);
            const BoneFrame f = extract_bone_frame(identity_mapping(), w, fc.up, nullptr);
            const BoneAngles a = compute_angles(f, fc.up);
            const int b = static_cast<int>(Bone::right_forearm);
            // Exact directions up/down have no meaningful θ; the float
            // rounding of a 30° facing leaves it at noise level.
            if (c.u == 0 || std::abs(c.f) + std::abs(c.l) > 0) {
                double dt = std::abs(a.horizontal_deg[b] - c.theta);
                dt = std::min(dt, 360 - dt);
                EXPECT_LT(dt, 1e-4) << fc.name << ", " << c.what << ": " << a.horizontal_deg[b];
            }
            EXPECT_NEAR(a.vertical_deg[b], c.phi, 1e-4) << fc.name << ", " << c.what;
            // The hanging left arm: straight down.
            EXPECT_NEAR(a.vertical_deg[static_cast<int>(Bone::left_forearm)], 180, 1e-9) << fc.name;
            // The torso: straight up.
            EXPECT_NEAR(a.vertical_deg[static_cast<int>(Bone::torso)], 0, 1e-9) << fc.name;
        }
    }
}

// An independent formulation: θ from acos of the normalized ground projection
// with the side from a triple product; φ from acos. Run on random bones and
// random fronts, away from the poles where acos is inaccurate.
TEST(Angles, MatchAnIndependentFormulation) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (UpAxis up : {UpAxis::y, UpAxis::z}) {
        const glm::dvec3 u = up_vector(up);
        for (int trial = 0; trial < 2000; ++trial) {
            BoneFrame f;
            glm::dvec3 r(uni(rng), uni(rng), uni(rng));
            r -= u * glm::dot(r, u);
            if (glm::length(r) < 0.1) continue;
            f.root_vector = glm::vec3(glm::normalize(r));
            for (auto& bone : f.bones) bone = glm::vec3(uni(rng), uni(rng), uni(rng)) * 40.0f;
            const BoneAngles a = compute_angles(f, up);

            const glm::dvec3 rr = glm::normalize(glm::dvec3(f.root_vector));
            for (int b = 0; b < kBoneCount; ++b) {
                const glm::dvec3 v(f.bones[b]);
                const glm::dvec3 g = v - u * glm::dot(v, u);
                const double cos_phi = glm::dot(v, u) / glm::length(v);
                if (glm::length(g) < 1e-3 * glm::length(v)) continue;
                double theta = deg(std::acos(std::clamp(glm::dot(glm::normalize(g), rr), -1.0, 1.0)));
                // Counter-clockwise seen from above: rr × g along +up.
                if (glm::dot(glm::cross(rr, g), u) < 0) theta = 360 - theta;
                double dt = std::abs(a.horizontal_deg[b] - theta);
                dt = std::min(dt, 360 - dt);
                EXPECT_LT(dt, 1e-6) << trial << " bone " << b;
                EXPECT_NEAR(a.vertical_deg[b], deg(std::acos(cos_phi)), 1e-6) << trial << " bone " << b;
                EXPECT_GE(a.horizontal_deg[b], 0.0);
                EXPECT_LT(a.horizontal_deg[b], 360.0);
            }
        }
    }
}

TEST(Angles, ComputedFromTheStoredFloats) {
    // The angles of a frame depend only on its float vectors: two worlds that
    // round to the same floats give bit-identical angles.
    Performer p({0, 1, 0}, {0, 0, 1});
    auto w1 = p.pose();
    auto w2 = w1;
    const int e = static_cast<int>(Role::right_elbow);
    const int wr = static_cast<int>(Role::right_wrist);
    w1[wr] = w1[e] + glm::dvec3(3.0, 1.0, 2.0);
    w2[wr] = w2[e] + glm::dvec3(3.0 + 1e-12, 1.0 - 1e-12, 2.0);
    const BoneFrame f1 = extract_bone_frame(identity_mapping(), w1, UpAxis::y, nullptr);
    const BoneFrame f2 = extract_bone_frame(identity_mapping(), w2, UpAxis::y, nullptr);
    ASSERT_EQ(f1.bones[1], f2.bones[1]);
    const BoneAngles a1 = compute_angles(f1, UpAxis::y);
    const BoneAngles a2 = compute_angles(f2, UpAxis::y);
    EXPECT_EQ(a1.horizontal_deg[1], a2.horizontal_deg[1]);
    EXPECT_EQ(a1.vertical_deg[1], a2.vertical_deg[1]);
    // And from a frame rebuilt by hand from stored values.
    BoneFrame stored;
    stored.bones = f1.bones;
    stored.root_vector = f1.root_vector;
    const BoneAngles a3 = compute_angles(stored, UpAxis::y);
    EXPECT_EQ(a1.horizontal_deg, a3.horizontal_deg);
    EXPECT_EQ(a1.vertical_deg, a3.vertical_deg);
}

TEST(Angles, ZeroLengthBoneIsZeroZero) {
    BoneFrame f;
    f.root_vector = glm::vec3(0, 0, 1);
    for (auto& b : f.bones) b = glm::vec3(0);
    f.bones[3] = glm::vec3(0, 0, -1);  // the only non-zero bone: back
    const BoneAngles a = compute_angles(f, UpAxis::y);
    for (int b = 0; b < kBoneCount; ++b) {
        if (b == 3) continue;
        EXPECT_EQ(a.horizontal_deg[b], 0.0);
        EXPECT_EQ(a.vertical_deg[b], 0.0);
    }
    EXPECT_NEAR(a.horizontal_deg[3], 180.0, 1e-12);
    EXPECT_NEAR(a.vertical_deg[3], 90.0, 1e-12);
}

TEST(Angles, AccurateNearThePoles) {
    BoneFrame f;
    f.root_vector = glm::vec3(0, 0, 1);
    for (auto& b : f.bones) b = glm::vec3(0, 1, 0);
    const float tiny = 1e-7f;
    f.bones[0] = glm::vec3(tiny, 1, 0);    // a hair to the left of straight up
    f.bones[1] = glm::vec3(0, -1, -tiny);  // a hair behind straight down
    f.bones[2] = glm::vec3(0, 1, 0);       // exactly up
    f.bones[3] = glm::vec3(0, -1, 0);      // exactly down
    const BoneAngles a = compute_angles(f, UpAxis::y);
    const double expect = deg(std::atan(static_cast<double>(tiny)));  // ~5.73e-6°
    // acos(dot/len) could not resolve this: 1 - cos(1e-7) is below double epsilon.
    EXPECT_NEAR(a.vertical_deg[0], expect, expect * 1e-9);
    EXPECT_NEAR(180.0 - a.vertical_deg[1], expect, expect * 1e-6);
    // θ is still defined by the tiny ground component.
    EXPECT_NEAR(a.horizontal_deg[0], 90.0, 1e-9);
    EXPECT_NEAR(a.horizontal_deg[1], 180.0, 1e-9);
    EXPECT_EQ(a.vertical_deg[2], 0.0);
    EXPECT_EQ(a.horizontal_deg[2], 0.0);
    EXPECT_EQ(a.vertical_deg[3], 180.0);
    EXPECT_EQ(a.horizontal_deg[3], 0.0);
}

TEST(Angles, ThetaJustRightOfFrontWrapsBelow360) {
    BoneFrame f;
    f.root_vector = glm::vec3(0, 0, 1);
    for (auto& b : f.bones) b = glm::vec3(0, 0, 1);
    // Toward the right (−X for this front) by far less than 360's rounding step.
    f.bones[0] = glm::vec3(-1e-30f, 0, 1);
    f.bones[1] = glm::vec3(-1e-3f, 0, 1);
    const BoneAngles a = compute_angles(f, UpAxis::y);
    EXPECT_GE(a.horizontal_deg[0], 0.0);
    EXPECT_LT(a.horizontal_deg[0], 360.0);
    EXPECT_NEAR(a.horizontal_deg[1], 360.0 - deg(std::atan(static_cast<double>(1e-3f))), 1e-9);
}

TEST(Angles, ARootVectorOffTheGroundIsProjected) {
    BoneFrame f;
    f.root_vector = glm::vec3(0, 5, 2);  // not unit, not horizontal: still faces +Z
    for (auto& b : f.bones) b = glm::vec3(1, 0, 0);  // the performer's left
    const BoneAngles a = compute_angles(f, UpAxis::y);
    EXPECT_NEAR(a.horizontal_deg[0], 90.0, 1e-12);
    f.root_vector = glm::vec3(0, 1, 0);  // vertical: the +Z fallback
    const BoneAngles b = compute_angles(f, UpAxis::y);
    EXPECT_NEAR(b.horizontal_deg[0], 90.0, 1e-12);
}

}  // namespace
}  // namespace posesketch
