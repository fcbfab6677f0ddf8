// The shape score of the shape ranking (ranking.h), computed from the
// direction cells the index keeps, and its lower bounds over runs of frames.
//
// The index keeps, per frame and bone, the cell of the bone's direction
// projected on the frontal plane (frontal_projection.h): 16 bits, the circle
// cut into 65536 cells of 0.0055°. Cell 0 (kNoDirection) marks a bone that
// projects to a point (it points straight at or away from the viewer); the
// directions that fall in cell 0 are kept as cell 1.
//
// A frame's shape score is the mean, over the drawn bones, of the angle
// between the drawn bone and the middle of the frame's cell for that bone;
// 90° for a bone without a direction, on the frame or in the drawing (a drawn
// bone of no length). It lies within half a cell (0.003°; 0.008° for a
// direction kept as cell 1) of shape_distance, the same mean over the frame's
// unrounded vectors, and needs no frame vectors: a search scores from memory.
// Sums are whole units of 2^-32 of a turn, so that comparisons are exact and
// equal cells score equal.
//
// Over a run of frames a bone's cells make an arc, kept coarser (256ths of the
// circle, one byte each for start and extent) for scanning many runs; the
// arcs give a lower bound on every frame's score: the run's bound.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "body_frame.h"
#include "roles.h"
#include "sketch.h"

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

// Angles in units of 2^-32 of a turn, and sums of them over bones.
using ScoreUnits = std::uint64_t;
constexpr ScoreUnits kAnyScore = ~ScoreUnits(0);  // no limit on a score
constexpr double kDegreesPerUnit = 360.0 / 4294967296.0;
constexpr std::uint32_t kRightAngleUnits = 1u << 30;

// The angle, in units, between a direction at `drawn` units (of a turn) and
// the middle of cell `frame`; a right angle for kNoDirection.
inline std::uint32_t bone_units(std::uint32_t drawn, DirectionCell frame) {
    if (frame == kNoDirection) return kRightAngleUnits;
    const std::uint32_t middle = (std::uint32_t(frame) << 16) | 0x8000u;
    const std::uint32_t apart = drawn - middle;                   // counter-clockwise, mod a turn
    return apart <= 0x80000000u ? apart : 0u - apart;             // the shorter way round
}

// Runs are bounded a block at a time (DrawingCells::run_bounds); arrays of
// arcs keep a block of padding past their last run.
constexpr std::size_t kRunBlock = 16;

// Coarse cells for arcs: 256 to the circle, a direction cell's top byte.
constexpr int kArcCells = 256;
constexpr unsigned kCellsPerArcCell = kDirectionCells / kArcCells;
constexpr int kUnitsPerArcCellShift = 24;  // an arc cell is 2^24 units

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

// One drawing, ready to score frames from their cells (kBoneCount a frame,
// Bone order) and to bound runs from their arcs. A run's bound is
// run_bound(the sum over i < count() of arc_distance(arc_cell(i), the run's
// arc of bone(i))).
class DrawingCells {
public:
    explicit DrawingCells(const Sketch& sketch);

    int count() const { return count_; }  // drawn bones of some length
    int bone(int i) const { return bone_[i]; }  // as a Bone
    std::uint8_t arc_cell(int i) const { return static_cast<std::uint8_t>(units_[i] >> kUnitsPerArcCellShift); }

    // The arc distances of n runs, summed over `bones` of the drawn bones
    // (drawn[j] < count(), whose arcs are starts[j] and extents[j], one byte a
    // run): sums[r] for every r < n, in arc cells. Works in whole blocks of
    // kRunBlock runs, so that the loop runs a block side by side with no tail:
    // starts and extents must stay readable, and sums writable, up to n
    // rounded up to a block; what it writes past n is not a bound.
    void run_bounds(const int* drawn, const std::uint8_t* const* starts, const std::uint8_t* const* extents,
                    int bones, std::size_t n, std::uint16_t* sums) const;
    // The bound of a run whose arc distances sum to `arc_cells`.
    ScoreUnits run_bound(unsigned arc_cells) const {
        return (ScoreUnits(arc_cells) << kUnitsPerArcCellShift) + no_length_;
    }

    // A frame's score, summed over the drawn bones; given up (returning
    // something above `enough`) as soon as the sum passes `enough`.
    ScoreUnits frame_score(const DirectionCell* cells, ScoreUnits enough = kAnyScore) const {
        ScoreUnits sum = no_length_;
        for (int i = 0; i < count_ && sum <= enough; ++i) sum += bone_units(units_[i], cells[bone_[i]]);
        return sum;
    }
    // A sum of units as the mean angle over the drawn bones, in degrees.
    double degrees(ScoreUnits units) const { return static_cast<double>(units) * degrees_per_unit_; }

private:
    std::array<int, kBoneCount> bone_{};             // the drawn bones of some length
    std::array<std::uint32_t, kBoneCount> units_{};  // their directions, in units of a turn
    int count_ = 0;
    ScoreUnits no_length_ = 0;       // a right angle for each drawn bone of no length
    double degrees_per_unit_ = 0.0;  // a unit over the number of drawn bones
};

}  // namespace posesketch
