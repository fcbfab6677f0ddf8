// The shape score of a frame seen from another view (query/view_score.h),
// against poses worked by hand: a Y-up performer facing +Z, so that its left
// is +X (left = up × forward), its right arm drawn or held in chosen directions.
#include "query/view_score.h"

#include <gtest/gtest.h>

#include "right_arm_poses.h"

namespace posesketch {
namespace {

using testing::right_arm_drawn;
using testing::right_arm_held;

TEST(ViewScore, AnArmPointedForwardIsSeenSidewaysFromTheSide) {
    // Both bones straight forward (+Z): end-on from the front (90° each).
    const BoneFrame forward = right_arm_held({0, 0, 1}, {0, 0, 1});
    // Seen from the performer's left (ψ = 90: x = -forward), forward is the viewer's left.
    const Sketch to_the_left = right_arm_drawn({-1, 0}, {-1, 0});
    EXPECT_NEAR(ViewedDrawing(to_the_left, 90, 0).fit(forward, UpAxis::y).score, 0.0, 1e-9);
    EXPECT_NEAR(ViewedDrawing(to_the_left, -90, 0).fit(forward, UpAxis::y).score, 180.0, 1e-9);
    EXPECT_NEAR(ViewedDrawing(to_the_left, 0, 0).fit(forward, UpAxis::y).score, 90.0, 1e-9);
    // An upper arm forward and a forearm raised, from ψ = 90: 0° and 0°; from the back: 90° and 0°.
    const BoneFrame raised = right_arm_held({0, 0, 1}, {0, 1, 0});
    const Sketch l_shape = right_arm_drawn({-1, 0}, {0, 1});
    EXPECT_NEAR(ViewedDrawing(l_shape, 90, 0).fit(raised, UpAxis::y).score, 0.0, 1e-9);
    EXPECT_NEAR(ViewedDrawing(l_shape, 180, 0).fit(raised, UpAxis::y).score, 45.0, 1e-9);
}

TEST(ViewScore, ARangeOfViewsFindsTheViewTheFrameFitsBest) {
    const BoneFrame forward = right_arm_held({0, 0, 1}, {0, 0, 1});
    const Sketch to_the_left = right_arm_drawn({-1, 0}, {-1, 0});
    // The bone is horizontal from every view but the front and back, so the range's score is 0 too.
    const ViewedDrawing range(to_the_left, 40, 30);
    EXPECT_NEAR(range.fit(forward, UpAxis::y).score, 0.0, 1e-9);
    // An upper arm raised 45° and turned halfway between left and forward,
    // (0.5, 0.707, 0.5): from ψ its picture x is 0.5 (cos ψ − sin ψ) =
    // 0.707 cos(ψ + 45°), so it is drawn up and to the viewer's left, at 135°,
    // only from ψ = 135. The forearm points straight up from every view.
    const BoneFrame diagonal = right_arm_held({0.5f, 0.70710678f, 0.5f}, {0, 1, 0});
    const Sketch drawn = right_arm_drawn({-1, 1}, {0, 1});
    const ViewedDrawing::Fit fit = ViewedDrawing(drawn, 110, 40).fit(diagonal, UpAxis::y);
    EXPECT_NEAR(fit.view_deg, 135.0, 1e-9);
    EXPECT_NEAR(fit.score, 0.0, 1e-4);
    EXPECT_LE(fit.score, ViewedDrawing(drawn, 110, 0).fit(diagonal, UpAxis::y).score);
    // The coarse fit is never below the fine one.
    EXPECT_GE(ViewedDrawing(drawn, 110, 40).coarse_fit(diagonal, UpAxis::y).score, fit.score);
}

}  // namespace
}  // namespace posesketch
