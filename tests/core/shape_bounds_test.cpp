// Direction cells, the arcs they make over frames and the bounds they give
// (shape_bounds.h), against hand-worked cells and a brute force over
// directions.
#include "shape_bounds.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

AngleArc arc_of(const std::vector<std::uint8_t>& cells) { return arc_of_cells(cells.data(), cells.size(), 1); }

// Whether a direction lies in the arc, written out without the library's arithmetic.
bool inside(const AngleArc& arc, double angle_deg) {
    if (arc.whole()) return true;
    double past = angle_deg - arc.start * kDegreesPerCell;
    while (past < 0) past += 360;
    while (past >= 360) past -= 360;
    return past <= arc.extent * kDegreesPerCell + 1e-9;
}

double angle_between(double a, double b) { return std::fabs(std::remainder(a - b, 360.0)); }

TEST(DirectionCell, FloorOfTheAngleInCellsAroundTheCircle) {
    EXPECT_EQ(direction_cell(0.0), 0);
    EXPECT_EQ(direction_cell(45.0), 32);       // exactly 32 cells
    EXPECT_EQ(direction_cell(46.0), 32);
    EXPECT_EQ(direction_cell(-90.0), 192);
    EXPECT_EQ(direction_cell(-0.001), 255);
    EXPECT_EQ(direction_cell(360.0 + 46.0), 32);
    EXPECT_EQ(direction_cell(std::nan("")), 0);
}

TEST(ArcOfCells, OneCellIsOneCellWide) {
    EXPECT_EQ(arc_of({32}), (AngleArc{32, 1}));
    EXPECT_TRUE(inside(arc_of({32}), 45.0));
    EXPECT_TRUE(inside(arc_of({32}), 46.4));
    EXPECT_FALSE(inside(arc_of({32}), 47.0));
}

TEST(ArcOfCells, ASlowTurnThroughTheBackStaysNarrow) {
    // Cells 120..136 passing 128 (180°): 17 cells from 120, not most of the circle.
    const AngleArc arc = arc_of({120, 124, 127, 130, 136, 133});
    EXPECT_EQ(arc, (AngleArc{120, 17}));
    // Passing 0: 250, 254, 3, 6 is 250 through 6.
    EXPECT_EQ(arc_of({250, 254, 3, 6, 1}), (AngleArc{250, 13}));
}

TEST(ArcOfCells, ReadsEveryStrideBytes) {
    const std::uint8_t rows[] = {10, 99, 12, 99, 11, 99};
    EXPECT_EQ(arc_of_cells(rows, 3, 2), (AngleArc{10, 3}));
}

TEST(ArcOfCells, WholeCircleWhenEmptyOrSweptAround) {
    EXPECT_TRUE(arc_of({}).whole());
    std::vector<std::uint8_t> sweep;
    for (int c = 0; c <= 260; c += 20) sweep.push_back(std::uint8_t(c));  // ..., 240, 4: once round
    EXPECT_TRUE(arc_of(sweep).whole());
    EXPECT_FALSE(arc_of({0, 100, 200}).whole());  // 201 cells: not yet round
}

TEST(ArcOfCells, EveryCellAddedLiesInTheArc) {
    std::mt19937 rng(5);
    std::normal_distribution<double> step(0.0, 25.0);
    std::uniform_real_distribution<double> start(-540.0, 540.0);
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<double> angles{start(rng)};
        const int n = 1 + static_cast<int>(rng() % 30);
        for (int i = 1; i < n; ++i) angles.push_back(angles.back() + step(rng));
        std::vector<std::uint8_t> cells;
        for (double a : angles) cells.push_back(direction_cell(a));
        const AngleArc arc = arc_of(cells);
        for (double a : angles) ASSERT_TRUE(inside(arc, a)) << "trial " << trial << " angle " << a;
    }
}

TEST(ArcDistance, HandWorkedInCells) {
    const AngleArc arc{64, 32};  // 90° to 135°
    EXPECT_EQ(arc_distance_cells(arc, direction_cell(100.0)), 0);
    EXPECT_EQ(arc_distance_cells(arc, direction_cell(150.0)), 10);  // cell 106: 10 past the end
    EXPECT_EQ(arc_distance_cells(arc, direction_cell(80.0)), 7);    // cell 56: more than 7 before the start
    EXPECT_EQ(arc_distance_cells(arc, direction_cell(-60.0)), 64);  // 150° away, capped at 90°
    EXPECT_EQ(arc_distance_cells(AngleArc{}, 17), 0);
}

// The bound against the least angle to a dense sample of the arc, for
// random directions of the drawn cell.
TEST(ArcDistance, NeverAboveTheTrueDistanceNorNinetyDegrees) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> direction(-360.0, 360.0);
    for (int trial = 0; trial < 3000; ++trial) {
        const AngleArc arc{std::uint8_t(rng()), std::uint8_t(rng() % 4 == 0 ? 255 : 1 + rng() % 160)};
        const double d = direction(rng);
        double least = 180.0;
        for (int i = 0; i <= 4000; ++i) {
            const double a = (arc.start + (arc.whole() ? 256.0 : arc.extent) * i / 4000.0) * kDegreesPerCell;
            least = std::min(least, angle_between(a, d));
        }
        const double bound = arc_distance_cells(arc, direction_cell(d)) * kDegreesPerCell;
        EXPECT_LE(bound, least + 1e-9) << int(arc.start) << "+" << int(arc.extent) << " at " << d;
        EXPECT_LE(bound, 90.0);
        EXPECT_GE(bound, std::min(least, 90.0) - 2 * kDegreesPerCell - 1e-9)
            << "the bound loses at most a cell on each side";
    }
}

}  // namespace
}  // namespace posesketch
