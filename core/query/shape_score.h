// The shape score of the shape ranking (query/result_order.h), the query side:
// one drawing scored against the direction cells the index keeps
// (features/direction_cells.h), and its lower bounds over runs of frames.
//
// A frame's shape score is the mean, over the drawn bones, of the angle
// between the drawn bone and the middle of the frame's cell for that bone;
// 90° for a bone without a direction, on the frame or in the drawing (a drawn
// bone of no length). It lies within half a cell (0.003°; 0.008° for a
// direction kept as cell 1) of shape_distance, the same mean over the frame's
// unrounded vectors, and needs no frame vectors: a search scores from memory.
// Sums are whole units of 2^-32 of a turn, so that comparisons are exact and
// equal cells score equal. A run's bound sums, over the drawn bones, the
// arc distance from the drawn direction to the bone's arc over the run.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "features/direction_cells.h"
#include "query/sketch.h"
#include "rig/roles.h"

namespace posesketch {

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

constexpr int kUnitsPerArcCellShift = 24;  // an arc cell is 2^24 units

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
