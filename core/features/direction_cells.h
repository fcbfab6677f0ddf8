// The direction cells an import keeps for every frame and bone, and the arcs
// they make over runs of frames: the index side of the shape ranking (its
// query side, a drawing scored against them, is query/shape_score.h).
//
// The index keeps, per frame and bone, the cell of the bone's direction
// projected on the frontal plane (frontal_projection.h): 16 bits, the circle
// cut into 65536 cells of 0.0055°. Cell 0 (kNoDirection) marks a bone that
// projects to a point (it points straight at or away from the viewer); the
// directions that fall in cell 0 are kept as cell 1.
//
// Over a run of frames a bone's cells make an arc, kept coarser (256ths of the
// circle, one byte each for start and extent) for scanning many runs; the
// arcs give a lower bound on every frame's score: the run's bound.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "features/body_frame.h"
#include "rig/roles.h"

namespace posesketch {

using DirectionCell = std::uint16_t;
constexpr int kDirectionCells = 65536;
constexpr double kDegreesPerCell = 360.0 / kDirectionCells;
constexpr DirectionCell kNoDirection = 0;

// The cell of a direction in degrees (any range): floor(angle / cell) mod
// 65536, or 1 where that is 0; kNoDirection for NaN (no direction).
DirectionCell direction_cell(double angle_deg);

// The cells the index keeps for a frame: each bone's projected direction
// (projected_bone_angles) through direction_cell, in Bone order.
std::array<DirectionCell, kBoneCount> frame_direction_cells(const BoneFrame& frame, UpAxis up);

// Runs are bounded a block at a time (DrawingCells::run_bounds); arrays of
// arcs keep a block of padding past their last run.
constexpr std::size_t kRunBlock = 16;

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
// whole circle when a bone has no direction on some frame.
AngleArc arc_of_cells(const DirectionCell* cells, std::size_t count, std::size_t stride);

// arc_of_cells of each of the ten bones over `frames` rows of kBoneCount
// cells (Bone order), in one call: what a run's arcs cost when there are
// hundreds of thousands of short runs.
void arcs_of_rows(const DirectionCell* rows, std::size_t frames, AngleArc* arcs);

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

}  // namespace posesketch
