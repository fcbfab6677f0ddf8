// Direction cells, the shape score from them, the arcs they make over frames
// and the bounds those give (shape_score.h), against hand-worked cells and
// scores, a brute force over directions and the shape distance computed from
// the unrounded vectors.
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
    EXPECT_EQ(direction_cell(0.0), 1);  // cell 0 is kept for no direction
    EXPECT_EQ(direction_cell(0.5 * kDegreesPerCell), 1);
    EXPECT_EQ(direction_cell(1.5 * kDegreesPerCell), 1);
    EXPECT_EQ(direction_cell(45.0), 8192);
    EXPECT_EQ(direction_cell(90.0 + 0.5 * kDegreesPerCell), 16384);
    EXPECT_EQ(direction_cell(-90.0), 49152);
    EXPECT_EQ(direction_cell(-1e-6), 65535);
    EXPECT_EQ(direction_cell(360.0 + 45.0), 8192);
    EXPECT_EQ(direction_cell(std::nan("")), kNoDirection);
    EXPECT_EQ(kNoDirection, 0);
}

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
    EXPECT_TRUE(arc_of({100, kNoDirection, 101}).whole());  // a frame where the bone had no direction
    EXPECT_TRUE(arc_of({kNoDirection}).whole());
    std::vector<DirectionCell> sweep;
    for (long c = 1; c <= 70001; c += 5000) sweep.push_back(DirectionCell(c & 0xFFFF));  // once round, never 0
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
