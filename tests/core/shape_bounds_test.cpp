// Direction cells, the arcs they make over frames and the bounds they give
// (shape_bounds.h), against hand-worked cells, a brute force over directions
// and the shape distance itself.
#include "shape_bounds.h"

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "frontal_projection.h"
#include "ranking.h"

namespace posesketch {
namespace {

constexpr double kDegreesPerArcCell = 360.0 / kArcCells;

AngleArc arc_of(const std::vector<DirectionCell>& cells) { return arc_of_cells(cells.data(), cells.size(), 1); }

// Whether a direction lies in the arc, written out without the library's arithmetic.
bool inside(const AngleArc& arc, double angle_deg) {
    if (arc.whole()) return true;
    double past = angle_deg - arc.start * kDegreesPerArcCell;
    while (past < 0) past += 360;
    while (past >= 360) past -= 360;
    return past <= arc.extent * kDegreesPerArcCell + 1e-9;
}

double angle_between(double a, double b) { return std::fabs(std::remainder(a - b, 360.0)); }

TEST(DirectionCell, FloorOfTheAngleInCellsAroundTheCircle) {
    EXPECT_EQ(direction_cell(0.0), 0);
    EXPECT_EQ(direction_cell(45.0), 8192);
    EXPECT_EQ(direction_cell(90.0 + 0.5 * kDegreesPerCell), 16384);
    EXPECT_EQ(direction_cell(-90.0), 49152);
    EXPECT_EQ(direction_cell(-1e-6), 65535);
    EXPECT_EQ(direction_cell(360.0 + 45.0), 8192);
    EXPECT_EQ(direction_cell(std::nan("")), 0);
}

TEST(CellDistance, TheShorterWayRoundLessACell) {
    EXPECT_EQ(cell_distance(5, 5), 0u);
    EXPECT_EQ(cell_distance(8192, 1), 8190u);
    EXPECT_EQ(cell_distance(1, 8192), 8190u);
    EXPECT_EQ(cell_distance(1, 65535), 1u);
    EXPECT_EQ(cell_distance(65535, 1), 1u);
    EXPECT_EQ(cell_distance(65000, 1000), 1535u);
    EXPECT_EQ(cell_distance(0, 32768), 32767u);  // opposite directions: 180° less a cell
}

TEST(CellDistance, AFramesCellZeroBoundsAtMostARightAngle) {
    EXPECT_EQ(cell_distance(32768, 0), kRightAngleCells);  // the bone may have had no direction: 90°
    EXPECT_EQ(cell_distance(1000, 0), 999u);
    EXPECT_EQ(cell_distance(0, 0), 0u);
}

TEST(ArcOfCells, OneCellLiesInOneArcCell) {
    EXPECT_EQ(arc_of({8192}), (AngleArc{32, 1}));
    EXPECT_TRUE(inside(arc_of({8192}), 45.0));
    EXPECT_FALSE(inside(arc_of({8192}), 47.0));
}

TEST(ArcOfCells, ASlowTurnThroughTheBackStaysNarrow) {
    // Through 180° (cell 32768): arc cells 121 to 132.
    EXPECT_EQ(arc_of({31000, 32000, 33000, 34000, 33500}), (AngleArc{121, 12}));
    // Through 0°: 64000 (arc cell 250) round to 1500 (arc cell 261, that is 5).
    EXPECT_EQ(arc_of({64000, 65000, 500, 1500}), (AngleArc{250, 12}));
}

TEST(ArcOfCells, ReadsEveryStrideCells) {
    const DirectionCell rows[] = {2560, 9, 3072, 9, 2816, 9};  // arc cells 10, 12, 11
    EXPECT_EQ(arc_of_cells(rows, 3, 2), (AngleArc{10, 3}));
}

TEST(ArcOfCells, WholeCircleWhenEmptySweptAroundOrThroughCellZero) {
    EXPECT_TRUE(arc_of({}).whole());
    EXPECT_TRUE(arc_of({100, 0, 101}).whole());  // a frame that may have had no direction
    EXPECT_TRUE(arc_of({0}).whole());
    std::vector<DirectionCell> sweep;
    for (long c = 1; c <= 70001; c += 5000) sweep.push_back(DirectionCell(c & 0xFFFF));  // once round
    EXPECT_TRUE(arc_of(sweep).whole());
    EXPECT_FALSE(arc_of({1, 20000, 40000}).whole());  // 220°: not yet round
}

TEST(ArcOfCells, EveryDirectionAddedLiesInTheArc) {
    std::mt19937 rng(5);
    std::normal_distribution<double> step(0.0, 25.0);
    std::uniform_real_distribution<double> start(-540.0, 540.0);
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<double> angles{start(rng)};
        const int n = 1 + static_cast<int>(rng() % 30);
        for (int i = 1; i < n; ++i) angles.push_back(angles.back() + step(rng));
        std::vector<DirectionCell> cells;
        for (double a : angles) cells.push_back(direction_cell(a));
        const AngleArc arc = arc_of(cells);
        for (double a : angles) ASSERT_TRUE(inside(arc, a)) << "trial " << trial << " angle " << a;
    }
}

TEST(ArcDistance, HandWorkedInArcCells) {
    const AngleArc arc{64, 32};  // 90° to 135°
    const auto at = [](double deg) { return std::uint8_t(direction_cell(deg) / kCellsPerArcCell); };
    EXPECT_EQ(arc_distance(arc, at(100.0)), 0);
    EXPECT_EQ(arc_distance(arc, at(150.0)), 10);  // arc cell 106: 10 past the end
    EXPECT_EQ(arc_distance(arc, at(80.0)), 7);    // arc cell 56: more than 7 before the start
    EXPECT_EQ(arc_distance(arc, at(-60.0)), 106);  // arc cell 213: 106 before the start (150°, less a cell)
    EXPECT_EQ(arc_distance(AngleArc{}, 17), 0);
}

// The arc bound against the least angle to a dense sample of the arc, for
// random directions.
TEST(ArcDistance, NeverAboveTheTrueDistance) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> direction(-360.0, 360.0);
    for (int trial = 0; trial < 3000; ++trial) {
        const AngleArc arc{std::uint8_t(rng()), std::uint8_t(rng() % 4 == 0 ? 255 : 1 + rng() % 160)};
        const double d = direction(rng);
        double least = 180.0;
        for (int i = 0; i <= 4000; ++i) {
            const double a = (arc.start + (arc.whole() ? 256.0 : arc.extent) * i / 4000.0) * kDegreesPerArcCell;
            least = std::min(least, angle_between(a, d));
        }
        const double bound =
            arc_distance(arc, std::uint8_t(direction_cell(d) / kCellsPerArcCell)) * kDegreesPerArcCell;
        EXPECT_LE(bound, least + 1e-9) << int(arc.start) << "+" << int(arc.extent) << " at " << d;
        EXPECT_GE(bound, least - 2 * kDegreesPerArcCell - 1e-9)
            << "the bound loses at most an arc cell on each side";
    }
}

// What the search relies on: on random frames and drawings, the frame bound
// is at most the shape distance, and within a hundredth of a degree of it
// unless a bone has no length (drawn or on the frame); the bound of a run's
// arcs is at most its frames' bounds.
TEST(DrawingBounds, NeverAboveTheShapeDistance) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 500; ++trial) {
        Sketch sketch;
        for (auto& j : sketch.joints)
            if (rng() % 5) j = glm::dvec2(g(rng), g(rng));
        if (trial % 7 == 0) sketch.joints[int(Role::right_elbow)] = sketch.joints[int(Role::right_shoulder)];
        bool any = false;
        for (int b = 0; b < kBoneCount; ++b) any |= sketch.bone(Bone(b)).has_value();
        if (!any) continue;
        const DrawingBounds bounds(sketch);
        const UpAxis up = trial % 2 ? UpAxis::y : UpAxis::z;
        std::vector<DirectionCell> cells;
        unsigned least = ~0u;
        for (int f = 0; f < 6; ++f) {
            BoneFrame frame{};
            for (auto& v : frame.bones) v = glm::vec3(g(rng), g(rng), g(rng));
            if (f == 3) frame.bones[0] = glm::vec3(0, 0, 0);  // projects to a point
            const glm::vec3 u = up == UpAxis::y ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
            glm::vec3 r(g(rng), g(rng), g(rng));
            frame.root_vector = glm::normalize(r - u * glm::dot(r, u));
            const auto angles = projected_bone_angles(frame, up);
            std::array<DirectionCell, kBoneCount> row;
            for (int b = 0; b < kBoneCount; ++b) row[b] = direction_cell(angles[b]);
            cells.insert(cells.end(), row.begin(), row.end());
            const unsigned bound = bounds.frame(row.data());
            least = std::min(least, bound);
            const double score = shape_distance(sketch, frame, up);
            ASSERT_LE(bounds.degrees(bound), score + 1e-9) << "trial " << trial << " frame " << f;
            const FrontalPlane plane(frame.root_vector, up);
            bool pointless = false;
            for (int b = 0; b < kBoneCount; ++b) {
                const auto d = sketch.bone(Bone(b));
                if (d) pointless |= glm::length(*d) == 0 || glm::length(plane.project(frame.bones[b])) == 0;
            }
            if (!pointless) {
                EXPECT_GE(bounds.degrees(bound), score - 0.012) << "trial " << trial << " frame " << f;
            }
        }
        std::array<AngleArc, kBoneCount> arcs;
        for (int b = 0; b < kBoneCount; ++b) arcs[b] = arc_of_cells(cells.data() + b, 6, kBoneCount);
        unsigned run = 0;
        for (int i = 0; i < bounds.count(); ++i) run += arc_distance(arcs[bounds.bone(i)], bounds.arc_cell(i));
        EXPECT_LE(run * kCellsPerArcCell, least) << "trial " << trial;
        // The loop form adds the same distances.
        std::vector<std::uint16_t> sums(1, 0);
        for (int i = 0; i < bounds.count(); ++i)
            bounds.add_arc_distances(i, &arcs[bounds.bone(i)].start, &arcs[bounds.bone(i)].extent, 1, sums.data());
        EXPECT_EQ(sums[0], run);
    }
}

}  // namespace
}  // namespace posesketch
