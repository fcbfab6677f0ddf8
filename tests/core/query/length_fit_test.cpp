// How well drawn bone lengths fit a frame (query/length_fit.h), on poses
// worked by hand: a Y-up performer facing +Z (its left is +X).
#include "query/length_fit.h"

#include <gtest/gtest.h>

#include "right_arm_poses.h"

namespace posesketch {
namespace {

using testing::right_arm_drawn;
using testing::right_arm_held;

TEST(LengthFit, AnExactProjectionAtAnyScaleFitsPerfectly) {
    // Upper arm to the viewer's left (the performer's right), forearm down, both length 1.
    const BoneFrame frame = right_arm_held({-1, 0, 0}, {0, -1, 0});
    EXPECT_NEAR(length_mismatch(right_arm_drawn({-30, 0}, {0, -30}), frame, UpAxis::y, 0), 0.0, 1e-12);
    // Drawn twice as long upper arm: relative lengths 4/3 and 2/3 against 1 and 1.
    EXPECT_NEAR(length_mismatch(right_arm_drawn({-2, 0}, {0, -1}), frame, UpAxis::y, 0), 1.0 / 3.0, 1e-12);
}

TEST(LengthFit, AForeshortenedBoneFitsAShortDrawnOne) {
    // The forearm points 60° toward the viewer (+Z) from straight down: seen at half its length.
    const BoneFrame frame = right_arm_held({-1, 0, 0}, {0, -0.5f, 0.8660254f});
    const Sketch short_forearm = right_arm_drawn({-2, 0}, {0, -1});
    const Sketch long_forearm = right_arm_drawn({-1, 0}, {0, -1});
    EXPECT_NEAR(length_mismatch(short_forearm, frame, UpAxis::y, 0), 0.0, 1e-6);
    EXPECT_NEAR(length_mismatch(long_forearm, frame, UpAxis::y, 0), 1.0 / 3.0, 1e-6);
    // From the performer's left side (view 90) the same forearm is seen whole, the upper arm end-on.
    EXPECT_NEAR(length_mismatch(right_arm_drawn({0.0001, 0}, {-0.866, -0.5}), frame, UpAxis::y, 90), 0.0, 1e-3);
}

TEST(LengthFit, NothingToCompareIsNoMismatch) {
    const BoneFrame frame = right_arm_held({0, 0, 1}, {0, 0, 1});  // both end-on from the front
    EXPECT_EQ(length_mismatch(right_arm_drawn({-1, 0}, {0, -1}), frame, UpAxis::y, 0), 0.0);
    EXPECT_EQ(length_mismatch(Sketch{}, frame, UpAxis::y, 0), 0.0);
}

}  // namespace
}  // namespace posesketch
