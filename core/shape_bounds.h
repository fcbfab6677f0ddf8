// Lower bounds on the shape distance (ranking.h), so that the shape ranking
// can skip the results that cannot reach its top without reading their
// frames.
//
// The index keeps, per frame and bone, the cell of the bone's projected
// direction (frontal_projection.h): one byte, the circle cut into 256 cells of
// 360/256 degrees (1.4°). Over a run of frames, a bone's cells make an arc.
// The angle between a drawn bone and the bone on a frame is at least the
// angle between the drawn direction's cell and the frame's cell, or the arc
// that holds it; and the mean of those over the drawn bones is at most the
// frame's shape distance. Each bound is also capped at 90°: a bone that
// projects to a point (pointing straight at the viewer) scores 90° whatever is
// drawn, and its cell (0) says nothing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "roles.h"
#include "sketch.h"

namespace posesketch {

constexpr int kDirectionCells = 256;
constexpr double kDegreesPerCell = 360.0 / kDirectionCells;

// The cell of a direction in degrees (any range): floor(angle / 1.40625)
// mod 256; 0 for NaN (no direction).
std::uint8_t direction_cell(double angle_deg);

// The directions from the start of cell `start` counter-clockwise through
// `extent` cells' width; extent kWholeCircle is every direction. One cell
// is {cell, 1}.
struct AngleArc {
    static constexpr std::uint8_t kWholeCircle = 255;
    std::uint8_t start = 0;
    std::uint8_t extent = kWholeCircle;

    bool whole() const { return extent == kWholeCircle; }
    bool operator==(const AngleArc& o) const { return start == o.start && extent == o.extent; }
};

// The arc of `count` cells read `stride` bytes apart, as a bone turns
// through them frame by frame: each cell is unwrapped against the one before,
// so a bone turning slowly through ±180° keeps a narrow arc.
AngleArc arc_of_cells(const std::uint8_t* cells, std::size_t count, std::size_t stride);

// A lower bound, in cells, of the angle between any direction of cell
// `drawn` and any direction of the arc, capped at 64 (90°): row arc.extent,
// column (drawn - arc.start) mod 256 of a table made once.
using ArcDistanceTable = std::uint8_t[kDirectionCells][kDirectionCells];
const ArcDistanceTable& arc_distance_table();
inline std::uint8_t arc_distance_cells(const ArcDistanceTable& table, const AngleArc& arc, std::uint8_t drawn) {
    return table[arc.extent][static_cast<std::uint8_t>(drawn - arc.start)];
}
inline std::uint8_t arc_distance_cells(const AngleArc& arc, std::uint8_t drawn) {
    return arc_distance_cells(arc_distance_table(), arc, drawn);
}

// One drawing's bounds: the least its shape distance can be on the frames of
// a run, from the run's arcs (one per bone, Bone order), or on one frame,
// from the frame's cells (kBoneCount bytes, Bone order); in cells summed
// over the drawn bones, converted by degrees().
class DrawingBounds {
public:
    explicit DrawingBounds(const Sketch& sketch);

    unsigned run(const AngleArc* arcs) const {
        unsigned sum = 0;
        for (int i = 0; i < count_; ++i) sum += arc_distance_cells(table_, arcs[bone_[i]], cell_[i]);
        return sum;
    }
    unsigned frame(const std::uint8_t* cells) const {
        unsigned sum = 0;
        for (int i = 0; i < count_; ++i) sum += arc_distance_cells(table_, AngleArc{cells[bone_[i]], 1}, cell_[i]);
        return sum;
    }
    double degrees(unsigned cells) const { return cells * degrees_per_cell_; }

private:
    const ArcDistanceTable& table_;
    std::array<int, kBoneCount> bone_{};          // the drawn bones of some length
    std::array<std::uint8_t, kBoneCount> cell_{};  // and their cells
    int count_ = 0;
    double degrees_per_cell_ = 0.0;  // a cell over the number of drawn bones
};

}  // namespace posesketch
