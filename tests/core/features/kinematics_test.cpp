#include "features/kinematics.h"

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

using C = Channel;
constexpr double kPi = 3.14159265358979323846;

int add_joint(Skeleton& s, const std::string& name, int parent, glm::dvec3 offset,
              std::vector<Channel> channels) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.channels = std::move(channels);
    j.first_channel = s.channel_count;
    s.channel_count += static_cast<int>(j.channels.size());
    s.joints.push_back(j);
    return static_cast<int>(s.joints.size()) - 1;
}

int add_end_site(Skeleton& s, int parent, glm::dvec3 offset) {
    const int j = add_joint(s, "", parent, offset, {});
    s.joints[j].end_site = true;
    return j;
}

// --- an independent reference: 4x4 homogeneous matrices, row-major, built
// from std::sin/std::cos in radians and multiplied by hand -------------------
using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 identity4() {
    Mat4 m{};
    for (int i = 0; i < 4; ++i) m[i][i] = 1.0;
    return m;
}

Mat4 mul(const Mat4& a, const Mat4& b) {
    Mat4 r{};
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k)
            for (int j = 0; j < 4; ++j) r[i][j] += a[i][k] * b[k][j];
    return r;
}

Mat4 translation(double x, double y, double z) {
    Mat4 m = identity4();
    m[0][3] = x;
    m[1][3] = y;
    m[2][3] = z;
    return m;
}

Mat4 axis_rotation(int axis, double degrees) {
    const double a = degrees * kPi / 180.0;
    const double c = std::cos(a), s = std::sin(a);
    Mat4 m = identity4();
    if (axis == 0) {  // x
        m[1][1] = c; m[1][2] = -s;
        m[2][1] = s; m[2][2] = c;
    } else if (axis == 1) {  // y
        m[0][0] = c; m[0][2] = s;
        m[2][0] = -s; m[2][2] = c;
    } else {  // z
        m[0][0] = c; m[0][1] = -s;
        m[1][0] = s; m[1][1] = c;
    }
    return m;
}

// Every joint's world matrix, straight from the BVH definition.
std::vector<Mat4> reference_world(const Skeleton& s, const std::vector<double>& values) {
    std::vector<Mat4> world(s.joints.size());
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        const Joint& joint = s.joints[j];
        double t[3] = {joint.offset.x, joint.offset.y, joint.offset.z};
        Mat4 r = identity4();
        for (std::size_t k = 0; k < joint.channels.size(); ++k) {
            const double v = values[joint.first_channel + k];
            switch (joint.channels[k]) {
                case C::Xposition: t[0] += v; break;
                case C::Yposition: t[1] += v; break;
                case C::Zposition: t[2] += v; break;
                case C::Xrotation: r = mul(r, axis_rotation(0, v)); break;
                case C::Yrotation: r = mul(r, axis_rotation(1, v)); break;
                case C::Zrotation: r = mul(r, axis_rotation(2, v)); break;
            }
        }
        const Mat4 local = mul(translation(t[0], t[1], t[2]), r);
        world[j] = joint.parent < 0 ? local : mul(world[joint.parent], local);
    }
    return world;
}

void expect_matches_reference(const Skeleton& s, const std::vector<double>& values, double tol,
                              const std::string& what) {
    ForwardKinematics fk(s);
    std::vector<glm::dvec3> world;
    fk.solve(values.data(), world);
    const auto ref = reference_world(s, values);
    ASSERT_EQ(world.size(), s.joints.size());
    ASSERT_EQ(fk.world_rotations().size(), s.joints.size());
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(world[j][a], ref[j][a][3], tol) << what << " joint " << j << " axis " << a;
            for (int b = 0; b < 3; ++b)
                // glm is column-major: [column][row].
                EXPECT_NEAR(fk.world_rotations()[j][b][a], ref[j][a][b], 1e-12)
                    << what << " joint " << j << " rotation " << a << "," << b;
        }
    }
}

// A CMU-daz-like chain: ZYX root with 6 channels, ZXY children, a
// Bandai-like 6-channel joint, a 0-channel joint, an End Site, and one joint
// whose CHANNELS interleave positions and rotations in an odd order.
Skeleton mixed_skeleton() {
    Skeleton s;
    const int root = add_joint(s, "hip", -1, {1.5, 90.0, -2.0},
                               {C::Xposition, C::Yposition, C::Zposition, C::Zrotation,
                                C::Yrotation, C::Xrotation});
    const int chest = add_joint(s, "chest", root, {0.0, 12.0, 0.5},
                                {C::Zrotation, C::Xrotation, C::Yrotation});
    const int collar = add_joint(s, "lCollar", chest, {3.0, 8.0, -1.0}, {});
    const int shoulder = add_joint(s, "lShldr", collar, {6.0, 0.0, 0.0},
                                   {C::Xposition, C::Yposition, C::Zposition, C::Zrotation,
                                    C::Xrotation, C::Yrotation});
    const int elbow = add_joint(s, "lForeArm", shoulder, {11.0, 0.2, -0.3},
                                {C::Zrotation, C::Xrotation, C::Yrotation});
    const int wrist = add_joint(s, "lHand", elbow, {9.5, 0.0, 0.4},
                                {C::Yrotation, C::Zposition, C::Xrotation, C::Xposition});
    add_end_site(s, wrist, {3.0, -0.5, 0.0});
    const int thigh = add_joint(s, "rThigh", root, {-4.0, -3.0, 0.0},
                                {C::Xrotation, C::Yrotation, C::Zrotation});
    const int shin = add_joint(s, "rShin", thigh, {0.0, -18.0, 0.5},
                               {C::Zrotation, C::Xrotation, C::Yrotation});
    add_end_site(s, shin, {0.0, -17.0, 0.0});
    return s;
}

TEST(ForwardKinematics, MatchesHomogeneousMatricesOnRandomFrames) {
    const Skeleton s = mixed_skeleton();
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> angle(-400.0, 400.0);
    std::uniform_real_distribution<double> pos(-30.0, 30.0);
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<double> values(s.channel_count);
        for (const Joint& j : s.joints)
            for (std::size_t k = 0; k < j.channels.size(); ++k)
                values[j.first_channel + k] = is_rotation(j.channels[k]) ? angle(rng) : pos(rng);
        // Exact zeros and multiples of 90 take their own paths.
        if (trial % 3 == 0) values[4] = 0.0;
        if (trial % 5 == 0) values[7] = -90.0;
        if (trial % 7 == 0) values[13] = 180.0;
        expect_matches_reference(s, values, 1e-10, "trial " + std::to_string(trial));
        if (::testing::Test::HasFailure()) break;
    }
}

TEST(ForwardKinematics, RestPoseIsTheSumOfOffsets) {
    const Skeleton s = mixed_skeleton();
    std::vector<double> zeros(s.channel_count, 0.0);
    ForwardKinematics fk(s);
    std::vector<glm::dvec3> world;
    fk.solve(zeros.data(), world);
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        glm::dvec3 sum(0.0);
        for (int k = static_cast<int>(j); k >= 0; k = s.joints[k].parent) sum += s.joints[k].offset;
        EXPECT_EQ(world[j], sum) << j;
        EXPECT_EQ(fk.world_rotations()[j], glm::dmat3(1.0)) << j;
    }
}

// A shoulder at the origin with one rotation channel per axis as listed.
Skeleton arm(std::vector<Channel> shoulder_channels, glm::dvec3 elbow_offset) {
    Skeleton s;
    const int shoulder = add_joint(s, "shoulder", -1, {0, 0, 0}, std::move(shoulder_channels));
    add_joint(s, "elbow", shoulder, elbow_offset, {});
    return s;
}

glm::dvec3 elbow_after(const Skeleton& s, std::vector<double> values) {
    ForwardKinematics fk(s);
    std::vector<glm::dvec3> world;
    fk.solve(values.data(), world);
    return world[1];
}

TEST(ForwardKinematics, HandWorkedAxisRotations) {
    // Right-handed rotations by 90°, exact thanks to the reduction in degrees.
    EXPECT_EQ(elbow_after(arm({C::Zrotation}, {1, 0, 0}), {90}), glm::dvec3(0, 1, 0));
    EXPECT_EQ(elbow_after(arm({C::Zrotation}, {1, 0, 0}), {-90}), glm::dvec3(0, -1, 0));
    EXPECT_EQ(elbow_after(arm({C::Xrotation}, {0, 1, 0}), {90}), glm::dvec3(0, 0, 1));
    EXPECT_EQ(elbow_after(arm({C::Yrotation}, {0, 0, 1}), {90}), glm::dvec3(1, 0, 0));
    EXPECT_EQ(elbow_after(arm({C::Yrotation}, {1, 0, 0}), {180}), glm::dvec3(-1, 0, 0));
    const glm::dvec3 e = elbow_after(arm({C::Zrotation}, {2, 0, 0}), {30});
    EXPECT_NEAR(e.x, std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(e.y, 1.0, 1e-15);
    EXPECT_EQ(e.z, 0.0);
}

TEST(ForwardKinematics, RotationsMultiplyInListedOrder) {
    // Z then X listed: R = Rz(90) Rx(90). (0,0,1) -> Rx -> (0,-1,0) -> Rz -> (1,0,0).
    EXPECT_EQ(elbow_after(arm({C::Zrotation, C::Xrotation}, {0, 0, 1}), {90, 90}), glm::dvec3(1, 0, 0));
    // X then Z: R = Rx(90) Rz(90). (0,0,1) -> Rz -> (0,0,1) -> Rx -> (0,-1,0).
    EXPECT_EQ(elbow_after(arm({C::Xrotation, C::Zrotation}, {0, 0, 1}), {90, 90}), glm::dvec3(0, -1, 0));
    // ZYX with all three: (1,0,0) -> Rx(90) -> (1,0,0) -> Ry(90) -> (0,0,-1) -> Rz(90) -> (0,0,-1).
    EXPECT_EQ(elbow_after(arm({C::Zrotation, C::Yrotation, C::Xrotation}, {1, 0, 0}), {90, 90, 90}),
              glm::dvec3(0, 0, -1));
    // ZXY: (1,0,0) -> Ry(90) -> (0,0,-1) -> Rx(90) -> (0,1,0) -> Rz(90) -> (-1,0,0).
    EXPECT_EQ(elbow_after(arm({C::Zrotation, C::Xrotation, C::Yrotation}, {1, 0, 0}), {90, 90, 90}),
              glm::dvec3(-1, 0, 0));
}

TEST(ForwardKinematics, PositionChannelsAddToOffsetBeforeRotation) {
    Skeleton s;
    const int root = add_joint(s, "root", -1, {5, 0, 0},
                               {C::Yrotation, C::Xposition, C::Yposition, C::Zposition});
    add_joint(s, "child", root, {0, 0, 2}, {});
    ForwardKinematics fk(s);
    std::vector<glm::dvec3> world;
    const double values[] = {90, 1, 2, 3};
    fk.solve(values, world);
    // Root at offset + position = (6, 2, 3), whatever the channel order; the
    // child's offset is turned by the root's Y 90: (0,0,2) -> (2,0,0).
    EXPECT_EQ(world[0], glm::dvec3(6, 2, 3));
    EXPECT_EQ(world[1], glm::dvec3(8, 2, 3));
}

TEST(ForwardKinematics, SixChannelChildTranslatesInParentFrame) {
    Skeleton s;
    const int root = add_joint(s, "joint_Root", -1, {0, 0, 0},
                               {C::Xposition, C::Yposition, C::Zposition, C::Zrotation,
                                C::Xrotation, C::Yrotation});
    add_joint(s, "Hips", root, {0, 100, 0},
              {C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation,
               C::Yrotation});
    ForwardKinematics fk(s);
    std::vector<glm::dvec3> world;
    // Root turned 90° about Z; the child's (offset + position) = (1, 100, 0)
    // in root space becomes (-100, 1, 0).
    const double values[] = {0, 0, 0, 90, 0, 0, 1, 0, 0, 0, 0, 0};
    fk.solve(values, world);
    EXPECT_EQ(world[1], glm::dvec3(-100, 1, 0));
}

TEST(ForwardKinematics, ZeroChannelJointsAndMultipleRoots) {
    Skeleton s;
    const int a = add_joint(s, "a", -1, {1, 2, 3}, {});
    add_joint(s, "b", a, {1, 0, 0}, {});
    add_joint(s, "c", -1, {0, 0, 0}, {C::Zrotation});
    add_joint(s, "d", 2, {1, 0, 0}, {});
    ForwardKinematics fk(s);
    std::vector<glm::dvec3> world(99, glm::dvec3(7.0));  // resized, not appended to
    const double values[] = {90};
    fk.solve(values, world);
    ASSERT_EQ(world.size(), 4u);
    EXPECT_EQ(world[0], glm::dvec3(1, 2, 3));
    EXPECT_EQ(world[1], glm::dvec3(2, 2, 3));
    EXPECT_EQ(world[2], glm::dvec3(0, 0, 0));
    EXPECT_EQ(world[3], glm::dvec3(0, 1, 0));
    EXPECT_EQ(fk.joint_count(), 4);
}

TEST(ForwardKinematics, SolvingAgainResetsEveryJoint) {
    const Skeleton s = mixed_skeleton();
    std::vector<double> v1(s.channel_count, 33.0), v2(s.channel_count, -12.5);
    ForwardKinematics fk(s), fresh(s);
    std::vector<glm::dvec3> w1, w2;
    fk.solve(v1.data(), w1);
    fk.solve(v2.data(), w1);
    fresh.solve(v2.data(), w2);
    EXPECT_EQ(w1, w2);
    EXPECT_EQ(fk.world_rotations(), fresh.world_rotations());
}

TEST(ForwardKinematics, RejectsMalformedSkeletons) {
    Skeleton s;
    add_joint(s, "a", -1, {0, 0, 0}, {C::Xrotation});
    add_joint(s, "b", 2, {0, 0, 0}, {});  // parent after it
    add_joint(s, "c", 0, {0, 0, 0}, {});
    try {
        ForwardKinematics fk(s);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
    }

    Skeleton t;
    add_joint(t, "root", -1, {0, 0, 0}, {C::Xrotation, C::Yrotation});
    t.channel_count = 1;  // the row is too short for root's channels
    try {
        ForwardKinematics fk(t);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("'root'"), std::string::npos) << e.what();
    }
}

TEST(SinCosDegrees, MatchesTheLibraryEverywhere) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> small(-720.0, 720.0);
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        const double d = i < 100000 ? small(rng) : (i - 150000) * 0.0137;
        double s, c;
        sincos_degrees(d, s, c);
        const double r = d * kPi / 180.0;
        worst = std::max({worst, std::abs(s - std::sin(r)), std::abs(c - std::cos(r))});
    }
    // The library's own argument rounding (d * π/180) contributes most of this.
    EXPECT_LT(worst, 1e-13);
}

TEST(SinCosDegrees, WithinTwoUlpOfExtendedPrecision) {
    // long double (64-bit mantissa on x86) as the reference, with the angle
    // converted to radians in that precision too.
    const long double pi = 3.14159265358979323846264338327950288L;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> angle(-720.0, 720.0);
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i) {
        const double d = angle(rng);
        double s, c;
        sincos_degrees(d, s, c);
        const long double r = static_cast<long double>(d) * pi / 180.0L;
        worst = std::max({worst, static_cast<double>(std::fabs(s - std::sin(r))),
                          static_cast<double>(std::fabs(c - std::cos(r)))});
    }
    EXPECT_LT(worst, 2.3e-16);  // 2 ulp of 1
}

TEST(SinCosDegrees, ExactAtQuarterTurnsAndSaneAtExtremes) {
    for (int k = -8; k <= 8; ++k) {
        double s, c;
        sincos_degrees(90.0 * k, s, c);
        const int q = ((k % 4) + 4) % 4;
        EXPECT_EQ(s, (q == 1 ? 1.0 : q == 3 ? -1.0 : 0.0)) << k;
        EXPECT_EQ(c, (q == 0 ? 1.0 : q == 2 ? -1.0 : 0.0)) << k;
    }
    double s, c;
    sincos_degrees(30.0, s, c);
    EXPECT_NEAR(s, 0.5, 1e-16);
    sincos_degrees(1e15 + 30.0, s, c);  // past the exact reduction: still on the circle
    EXPECT_NEAR(s * s + c * c, 1.0, 1e-12);
    sincos_degrees(std::nan(""), s, c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c));
    sincos_degrees(INFINITY, s, c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace posesketch
