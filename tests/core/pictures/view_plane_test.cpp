// Views of a figure (METHOD §7) on hand-worked points: which way the
// performer faces the viewer, where their left side lands, what is near.
#include "pictures/view_plane.h"

#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "features/frontal_projection.h"

namespace posesketch {
namespace {

// Y up, facing +Z: the performer's left is +X.
const glm::dvec3 kFront(0, 0, 1), kLeft(1, 0, 0), kUp(0, 1, 0);

void expect_near(glm::dvec2 got, glm::dvec2 want) {
    EXPECT_NEAR(got.x, want.x, 1e-12) << "x";
    EXPECT_NEAR(got.y, want.y, 1e-12) << "y";
}

TEST(ViewPlane, FrontPutsTheLeftSideOnTheViewersRightAndFacesTheViewer) {
    const ViewPlane plane(kFront, UpAxis::y, View::front());
    expect_near(plane.project(kLeft), {1, 0});
    expect_near(plane.project(kUp), {0, 1});
    expect_near(plane.project(kFront), {0, 0});  // depth is lost
    EXPECT_GT(plane.depth(kFront), 0.0);          // the front is nearer the viewer
    EXPECT_NEAR(plane.depth(kLeft), 0.0, 1e-12);
}

TEST(ViewPlane, SideIsSeenFromThePerformersLeftWhoFacesTheViewersLeft) {
    const ViewPlane plane(kFront, UpAxis::y, View::side());
    expect_near(plane.project(kFront), {-1, 0});  // x = cos 90 left - sin 90 forward
    expect_near(plane.project(kUp), {0, 1});
    EXPECT_GT(plane.depth(kLeft), 0.0);  // the left side is the near one
    EXPECT_NEAR(plane.depth(kFront), 0.0, 1e-12);
}

TEST(ViewPlane, BehindMirrorsTheFront) {
    const ViewPlane plane(kFront, UpAxis::y, View{false, 180});
    expect_near(plane.project(kLeft), {-1, 0});
    EXPECT_LT(plane.depth(kFront), 0.0);
}

TEST(ViewPlane, AnyAngleFollowsMethodSeven) {
    const double psi = 30.0, c = std::cos(psi * M_PI / 180), s = std::sin(psi * M_PI / 180);
    const ViewPlane plane(kFront, UpAxis::y, View{false, psi});
    const glm::dvec3 p(0.3, -0.7, 1.9);  // left 0.3, up -0.7, forward 1.9
    expect_near(plane.project(p), {c * 0.3 - s * 1.9, -0.7});
    EXPECT_NEAR(plane.depth(p), c * 1.9 + s * 0.3, 1e-12);
}

TEST(ViewPlane, TopLooksDownWithTheFrontTowardTheBottomOfThePicture) {
    const ViewPlane plane(kFront, UpAxis::y, View::top());
    expect_near(plane.project(kLeft), {1, 0});
    expect_near(plane.project(kFront), {0, -1});
    EXPECT_GT(plane.depth(kUp), 0.0);  // the head is nearer than the feet
    // A right-handed picture: x × y points at the viewer.
    const glm::dvec3 x = kLeft, y = -kFront;
    EXPECT_EQ(glm::cross(x, y), kUp);
}

TEST(ViewPlane, ZUpFilesFaceMinusYWithTheSameLeft) {
    const ViewPlane plane(glm::dvec3(0, -1, 0), UpAxis::z, View::front());
    expect_near(plane.project(glm::dvec3(1, 0, 0)), {1, 0});
    expect_near(plane.project(glm::dvec3(0, 0, 1)), {0, 1});
}

// pose_sketch relies on it: the front view is the index's frontal plane,
// bit for bit, for any stored r.
TEST(ViewPlane, FrontIsTheFrontalPlaneExactly) {
    std::mt19937 rng(7);
    std::normal_distribution<double> g;
    for (int i = 0; i < 1000; ++i) {
        const UpAxis up = i % 2 ? UpAxis::y : UpAxis::z;
        const glm::vec3 r = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
        const glm::vec3 v(g(rng), g(rng), g(rng));
        const glm::dvec2 frontal = FrontalPlane(r, up).project(v);
        const glm::dvec2 view = ViewPlane(glm::dvec3(r), up, View::front()).project(glm::dvec3(v));
        ASSERT_EQ(frontal.x, view.x);
        ASSERT_EQ(frontal.y, view.y);
    }
}

TEST(ViewName, NamesTheThreeViewsAndWritesDegrees) {
    EXPECT_EQ(view_name(View::front()), "front");
    EXPECT_EQ(view_name(View::side()), "side");
    EXPECT_EQ(view_name(View::top()), "top");
    EXPECT_EQ(view_name(View{false, 22.5}), "22.5");
}

TEST(ProjectFigure, PutsThePelvisAtTheOriginAndKeepsWhereItWas) {
    FigurePose pose;
    for (int r = 0; r < kRoleCount; ++r) pose.joints[r] = glm::dvec3(r, 100 + r, 2 * r);
    pose.joints[static_cast<int>(Role::pelvis)] = glm::dvec3(5, 90, -3);
    const ProjectedFigure f = project_figure(pose, View::front());
    expect_near(*f.joints.joints[static_cast<int>(Role::pelvis)], {0, 0});
    expect_near(f.pelvis, {5, 90});
    const int head = static_cast<int>(Role::head);
    expect_near(*f.joints.joints[head], {head - 5.0, 100 + head - 90.0});
    EXPECT_NEAR(f.depth[head], 2 * head + 3.0, 1e-12);
}

}  // namespace
}  // namespace posesketch
