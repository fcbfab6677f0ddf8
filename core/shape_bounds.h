// Lower bounds on the shape distance (ranking.h), so that the shape ranking
// can skip the results that cannot reach its top without reading their
// frames.
//
// The index keeps, per frame and bone, the cell of the bone's direction
// projected on the frontal plane (frontal_projection.h): 16 bits, the circle
// cut into 65536 cells of 0.0055°. The angle between a drawn bone and the
// bone on a frame is at least the angle between their cells, less a cell; the
// mean of those over the drawn bones is at most the frame's shape distance,
// and so a bound within a few thousandths of a degree of it. Over a run of
// frames a bone's cells make an arc, kept coarser (256ths of the circle, one
// byte each for start and extent) for scanning many runs: the run's bound.
// A bone that projects to a point (pointing straight at the viewer) scores 90°
// whatever is drawn and gets cell 0, which is also the cell of directions
// within 0.0055° above the left: a frame's cell 0 bounds at most 90°, and an
// arc through cell 0 is the whole circle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "roles.h"
#include "sketch.h"

namespace posesketch {

using DirectionCell = std::uint16_t;
constexpr int kDirectionCells = 65536;
constexpr double kDegreesPerCell = 360.0 / kDirectionCells;
constexpr unsigned kRightAngleCells = kDirectionCells / 4;

// The cell of a direction in degrees (any range): floor(angle / cell) mod
// 65536; 0 for NaN (no direction).
DirectionCell direction_cell(double angle_deg);

// A lower bound, in cells, of the angle between a direction of cell `drawn`
// and the bone whose cell on a frame is `frame`: the angle between the cells
// less one, at most 90° for cell 0 (the bone may have had no direction).
inline unsigned cell_distance(DirectionCell drawn, DirectionCell frame) {
    const int apart = static_cast<std::int16_t>(static_cast<DirectionCell>(drawn - frame));  // the shorter way round
    const unsigned cells = static_cast<unsigned>(apart < 0 ? -apart : apart);
    const unsigned least = cells == 0 ? 0 : cells - 1;
    return frame == 0 && least > kRightAngleCells ? kRightAngleCells : least;
}

// Coarse cells for arcs: 256 to the circle, a direction cell's top byte.
constexpr int kArcCells = 256;
constexpr unsigned kCellsPerArcCell = kDirectionCells / kArcCells;

// The directions from the start of arc cell `start` counter-clockwise through
// `extent` arc cells' width; extent kWholeCircle is every direction.
struct AngleArc {
    static constexpr std::uint8_t kWholeCircle = 255;
    std::uint8_t start = 0;
    std::uint8_t extent = kWholeCircle;

    bool whole() const { return extent == kWholeCircle; }
    bool operator==(const AngleArc& o) const { return start == o.start && extent == o.extent; }
};

// The arc holding `count` direction cells read `stride` cells apart, as a
// bone turns through them frame by frame: each cell is unwrapped against the
// one before, so a bone turning slowly through ±180° keeps a narrow arc. The
// whole circle when a cell is 0 (maybe no direction).
AngleArc arc_of_cells(const DirectionCell* cells, std::size_t count, std::size_t stride);

// A lower bound, in arc cells, of the angle between any direction of arc
// cell `drawn` and any direction of the arc [start, start + extent]: a
// direction of [d, d+1) cells past its start lies at least d - extent past
// its end, and more than 255 - d before its start. Byte arithmetic only, so
// that a loop over many arcs runs many side by side.
inline std::uint8_t arc_distance(std::uint8_t drawn, std::uint8_t start, std::uint8_t extent) {
    const std::uint8_t past_start = static_cast<std::uint8_t>(drawn - start);
    const std::uint8_t past_end = static_cast<std::uint8_t>((past_start > extent ? past_start : extent) - extent);
    const std::uint8_t before_start = static_cast<std::uint8_t>(kArcCells - 1 - past_start);
    return past_end < before_start ? past_end : before_start;  // 0 inside the arc and for the whole circle
}
inline std::uint8_t arc_distance(const AngleArc& arc, std::uint8_t drawn) {
    return arc_distance(drawn, arc.start, arc.extent);
}

// One drawing's bounds: the least its shape distance can be on any frame of
// a run, from the run's arcs, or on one frame, from its cells (kBoneCount,
// Bone order); in direction cells summed over the drawn bones, converted by
// degrees(). A run's bound is the sum over the drawn bones (bone(i), i <
// count()) of arc_distance(arc_cell(i), ...) in arc cells.
class DrawingBounds {
public:
    explicit DrawingBounds(const Sketch& sketch);

    int count() const { return count_; }                       // drawn bones of some length
    int bone(int i) const { return bone_[i]; }                 // as a Bone
    std::uint8_t arc_cell(int i) const { return arc_cell_[i]; }

    // Adds, for n runs, drawn bone i's distance to each run's arc of that
    // bone (given as starts and extents) to sums[r], in arc cells.
    // (Distinct arrays: restrict lets the compiler run the loop side by side.)
    void add_arc_distances(int i, const std::uint8_t* __restrict starts, const std::uint8_t* __restrict extents,
                           std::size_t n, std::uint16_t* __restrict sums) const {
        const std::uint8_t cell = arc_cell_[i];
        for (std::size_t r = 0; r < n; ++r) sums[r] = static_cast<std::uint16_t>(sums[r] + arc_distance(cell, starts[r], extents[r]));
    }
    unsigned frame(const DirectionCell* cells) const {
        unsigned sum = 0;
        for (int i = 0; i < count_; ++i) sum += cell_distance(cell_[i], cells[bone_[i]]);
        return sum;
    }
    double degrees(unsigned cells) const { return cells * degrees_per_cell_; }

    // How far a frame's score can lie above its bound, in the same cells: two
    // cells a bone (one for each side's cell width), when every drawn bone
    // has a length and none of the frame's cells is 0 (see frame_is_exact).
    unsigned slack() const { return 2u * static_cast<unsigned>(count_); }
    bool frame_is_exact(const DirectionCell* cells) const {
        if (count_ != drawn_) return false;
        for (int i = 0; i < count_; ++i)
            if (cells[bone_[i]] == 0) return false;
        return true;
    }

private:
    std::array<int, kBoneCount> bone_{};            // the drawn bones of some length
    std::array<DirectionCell, kBoneCount> cell_{};  // their cells
    std::array<std::uint8_t, kBoneCount> arc_cell_{};  // their arc cells
    int count_ = 0;
    int drawn_ = 0;                  // drawn bones, of any length
    double degrees_per_cell_ = 0.0;  // a cell over the number of drawn bones
};

}  // namespace posesketch
