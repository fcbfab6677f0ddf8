// The frontal plane of a frame (METHOD §4) on hand-worked frames.
#include "features/frontal_projection.h"

#include <cmath>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

BoneFrame facing(glm::vec3 root_vector) {
    BoneFrame f{};
    f.root_vector = root_vector;
    return f;
}

TEST(FrontalPlane, YUpFacingPlusZHasLeftAlongPlusX) {
    const FrontalPlane plane(glm::vec3(0, 0, 1), UpAxis::y);
    EXPECT_EQ(plane.project(glm::vec3(1, 0, 0)), glm::dvec2(1, 0));
    EXPECT_EQ(plane.project(glm::vec3(0, 2, 0)), glm::dvec2(0, 2));
    EXPECT_EQ(plane.project(glm::vec3(0, 0, 5)), glm::dvec2(0, 0));  // depth is lost
}

TEST(FrontalPlane, ZUpFacingMinusYHasLeftAlongPlusX) {
    const FrontalPlane plane(glm::vec3(0, -1, 0), UpAxis::z);
    EXPECT_EQ(plane.project(glm::vec3(1, 0, 0)), glm::dvec2(1, 0));
    EXPECT_EQ(plane.project(glm::vec3(0, 0, 1)), glm::dvec2(0, 1));
}

TEST(FrontalPlane, AHandMadeFrontIsFlattenedFirst) {
    const FrontalPlane plane(glm::vec3(0, 3, 1), UpAxis::y);  // leans up: the same plane as +Z
    const glm::dvec2 p = plane.project(glm::vec3(1, 1, 0));
    EXPECT_NEAR(p.x, 1.0, 1e-12);
    EXPECT_NEAR(p.y, 1.0, 1e-12);
}

TEST(ProjectedBoneAngles, DegreesCounterClockwiseFromLeftAndNaNEndOn) {
    BoneFrame f = facing(glm::vec3(0, 0, 1));
    f.bones[0] = glm::vec3(1, 0, 0);     // along left: 0°
    f.bones[1] = glm::vec3(0, -1, 0);    // down: -90°
    f.bones[2] = glm::vec3(-1, 0, 0.5);  // right: 180°
    f.bones[3] = glm::vec3(1, 1, 0);     // up and left: 45°
    f.bones[4] = glm::vec3(0, 0, -1);    // toward the back: no direction
    const auto a = projected_bone_angles(f, UpAxis::y);
    EXPECT_DOUBLE_EQ(a[0], 0.0);
    EXPECT_DOUBLE_EQ(a[1], -90.0);
    EXPECT_DOUBLE_EQ(a[2], 180.0);
    EXPECT_DOUBLE_EQ(a[3], 45.0);
    EXPECT_TRUE(std::isnan(a[4]));
}

}  // namespace
}  // namespace posesketch
