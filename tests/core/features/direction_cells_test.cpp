// Direction cells and the arcs they make over frames
// (features/direction_cells.h), against hand-worked cells and a brute force
// over directions.
#include "features/direction_cells.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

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

// The ten bones' arcs in one call are each bone's arc_of_cells: rows of
// every length from none on (and a few of thousands), turning slowly or
// fast, across the wrap, with cells of no direction here and there.
TEST(ArcsOfRows, EachBoneIsItsArcOfCells) {
    std::mt19937 rng(17);
    for (int trial = 0; trial < 3010; ++trial) {
        const std::size_t frames = trial < 3000 ? trial % 40 : 1000 + 700 * (trial - 3000);
        const int spread = trial % 3 == 0 ? 40000 : trial % 3 == 1 ? 3000 : 200;
        std::vector<DirectionCell> rows(std::max<std::size_t>(frames, 1) * kBoneCount);
        for (int b = 0; b < kBoneCount; ++b) {
            DirectionCell c = static_cast<DirectionCell>(rng());
            for (std::size_t f = 0; f < frames; ++f) {
                c = static_cast<DirectionCell>(c + static_cast<int>(rng() % (2 * spread + 1)) - spread);
                rows[f * kBoneCount + b] = rng() % 97 == 0 ? kNoDirection : c;
            }
        }
        AngleArc arcs[kBoneCount];
        arcs_of_rows(rows.data(), frames, arcs);
        for (int b = 0; b < kBoneCount; ++b)
            ASSERT_EQ(arcs[b], arc_of_cells(rows.data() + b, frames, kBoneCount)) << "trial " << trial << " bone " << b;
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

}  // namespace
}  // namespace posesketch
