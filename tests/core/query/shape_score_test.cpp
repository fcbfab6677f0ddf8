// The shape score from direction cells and the bounds their arcs give
// (query/shape_score.h), against hand-worked cells and scores, a brute force
// over directions and the shape distance computed from the unrounded vectors.
#include "query/shape_score.h"

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "features/frontal_projection.h"
#include "query/closest_frame.h"

namespace posesketch {
namespace {

TEST(BoneUnits, FromTheMiddleOfTheCellTheShorterWayRound) {
    constexpr std::uint32_t half_cell = 1u << 15, cell = 1u << 16;
    EXPECT_EQ(bone_units(8192u << 16, 8192), half_cell);               // 45°, in its own cell
    EXPECT_EQ(bone_units((8192u << 16) + half_cell, 8192), 0u);        // at the middle
    EXPECT_EQ(bone_units(8192u << 16, 8193), half_cell + cell);        // the next cell up
    EXPECT_EQ(bone_units(8194u << 16, 8192), cell + half_cell);        // and down
    EXPECT_EQ(bone_units(0, 32768), (1u << 31) - half_cell);           // nearly opposite, the short way round
    EXPECT_EQ(bone_units(half_cell, 32768), 1u << 31);                 // exactly opposite: 180°
    EXPECT_EQ(bone_units(0xFFFF0000u, 1), 2 * cell + half_cell);       // across 0°
    EXPECT_EQ(bone_units(0xFFFF0000u, kNoDirection), kRightAngleUnits);  // no direction: 90° from anything
    EXPECT_EQ(bone_units(1u << 31, kNoDirection), kRightAngleUnits);
}

TEST(DrawingCells, HandWorkedScore) {
    Sketch s;  // the right arm: the upper arm out at 180°, the forearm straight down (270°)
    s.joints[int(Role::right_shoulder)] = glm::dvec2(0.0, 0.0);
    s.joints[int(Role::right_elbow)] = glm::dvec2(-1.0, 0.0);
    s.joints[int(Role::right_wrist)] = glm::dvec2(-1.0, -1.0);
    const DrawingCells drawing(s);
    ASSERT_EQ(drawing.count(), 2);
    std::array<DirectionCell, kBoneCount> cells{};
    cells[int(Bone::right_upper_arm)] = 32768 + 8192;  // 225°: 45° off, less half a cell
    cells[int(Bone::right_forearm)] = 49152;           // 270°: half a cell off
    EXPECT_EQ(drawing.frame_score(cells.data()), (1u << 29) + (1u << 15) + (1u << 15));
    EXPECT_NEAR(drawing.degrees(drawing.frame_score(cells.data())), (45.0 + kDegreesPerCell) / 2, 1e-9);
    cells[int(Bone::right_forearm)] = kNoDirection;  // the forearm seen end-on: 90°
    EXPECT_NEAR(drawing.degrees(drawing.frame_score(cells.data())), (45.0 + kDegreesPerCell / 2 + 90.0) / 2, 1e-9);
    // An undrawn bone's cell does not count.
    cells[int(Bone::left_shin)] = 12345;
    EXPECT_NEAR(drawing.degrees(drawing.frame_score(cells.data())), (45.0 + kDegreesPerCell / 2 + 90.0) / 2, 1e-9);
    // A drawn bone of no length is 90° on every frame, and in every run's bound.
    s.joints[int(Role::right_wrist)] = s.joints[int(Role::right_elbow)];
    const DrawingCells pointless(s);
    EXPECT_EQ(pointless.count(), 1);
    EXPECT_NEAR(pointless.degrees(pointless.frame_score(cells.data())), (45.0 + kDegreesPerCell / 2 + 90.0) / 2, 1e-9);
    EXPECT_EQ(pointless.run_bound(0), kRightAngleUnits);
    EXPECT_EQ(pointless.run_bound(3), kRightAngleUnits + (3ull << kUnitsPerArcCellShift));
}

// What the search relies on, on random frames and drawings: the score from the
// cells lies within half a cell of the shape distance from the vectors, and
// the bound of a run's arcs is at most its frames' scores.
TEST(DrawingCells, ScoreWithinHalfACellOfTheShapeDistanceAndRunBoundsBelowIt) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    int checked = 0;
    for (int trial = 0; trial < 500; ++trial) {
        Sketch sketch;
        for (auto& j : sketch.joints)
            if (rng() % 5) j = glm::dvec2(g(rng), g(rng));
        if (trial % 7 == 0) sketch.joints[int(Role::right_elbow)] = sketch.joints[int(Role::right_shoulder)];
        bool any = false;
        for (int b = 0; b < kBoneCount; ++b) any |= sketch.bone(Bone(b)).has_value();
        if (!any) continue;
        const DrawingCells drawing(sketch);
        const UpAxis up = trial % 2 ? UpAxis::y : UpAxis::z;
        std::vector<DirectionCell> cells;
        ScoreUnits least = ~ScoreUnits(0);
        for (int f = 0; f < 6; ++f) {
            BoneFrame frame{};
            for (auto& v : frame.bones) v = glm::vec3(g(rng), g(rng), g(rng));
            if (f == 3) frame.bones[0] = glm::vec3(0, 0, 0);  // projects to a point
            const glm::vec3 u = up == UpAxis::y ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
            glm::vec3 r(g(rng), g(rng), g(rng));
            frame.root_vector = glm::normalize(r - u * glm::dot(r, u));
            const auto row = frame_direction_cells(frame, up);
            cells.insert(cells.end(), row.begin(), row.end());
            const ScoreUnits score = drawing.frame_score(row.data());
            least = std::min(least, score);
            ASSERT_NEAR(drawing.degrees(score), shape_distance(sketch, frame, up), kDegreesPerCell / 2 + 1e-9)
                << "trial " << trial << " frame " << f;
            ++checked;
        }
        std::array<AngleArc, kBoneCount> arcs;
        for (int b = 0; b < kBoneCount; ++b) arcs[b] = arc_of_cells(cells.data() + b, 6, kBoneCount);
        unsigned run = 0;
        for (int i = 0; i < drawing.count(); ++i) run += arc_distance(arcs[drawing.bone(i)], drawing.arc_cell(i));
        EXPECT_LE(drawing.run_bound(run), least) << "trial " << trial;
    }
    EXPECT_GT(checked, 2000);
}

// The block form against arc_distance run by run, for counts of runs around
// a block, over all the drawn bones and over some of them.
TEST(DrawingCells, RunBoundsSumEachRunsArcDistances) {
    std::mt19937 rng(17);
    std::normal_distribution<double> g;
    Sketch sketch;
    for (auto& j : sketch.joints) j = glm::dvec2(g(rng), g(rng));
    const DrawingCells drawing(sketch);
    ASSERT_EQ(drawing.count(), kBoneCount);
    for (std::size_t n : {1u, 15u, 16u, 17u, 40u}) {
        std::vector<std::vector<std::uint8_t>> starts(kBoneCount), extents(kBoneCount);
        for (int b = 0; b < kBoneCount; ++b)
            for (std::size_t r = 0; r < n + kRunBlock; ++r) {  // a block of padding, as CombinationIndex keeps
                starts[b].push_back(std::uint8_t(rng()));
                extents[b].push_back(std::uint8_t(rng() % 4 == 0 ? AngleArc::kWholeCircle : rng() % 100));
            }
        for (int bones : {kBoneCount, 3}) {
            std::array<int, kBoneCount> drawn{};
            std::array<const std::uint8_t*, kBoneCount> s{}, e{};
            for (int j = 0; j < bones; ++j) {
                drawn[j] = (j * 3) % kBoneCount;  // every third drawn bone, in another order
                s[j] = starts[drawing.bone(drawn[j])].data();
                e[j] = extents[drawing.bone(drawn[j])].data();
            }
            std::vector<std::uint16_t> sums(n + kRunBlock, 0xBEEF);
            drawing.run_bounds(drawn.data(), s.data(), e.data(), bones, n, sums.data());
            for (std::size_t r = 0; r < n; ++r) {
                unsigned want = 0;
                for (int j = 0; j < bones; ++j) want += arc_distance(drawing.arc_cell(drawn[j]), s[j][r], e[j][r]);
                ASSERT_EQ(sums[r], want) << n << " runs, " << bones << " bones, run " << r;
            }
            // Whole blocks only: nothing past the last block of n.
            const std::size_t blocks_end = (n + kRunBlock - 1) / kRunBlock * kRunBlock;
            for (std::size_t r = blocks_end; r < sums.size(); ++r) EXPECT_EQ(sums[r], 0xBEEF) << r;
        }
    }
}

}  // namespace
}  // namespace posesketch
