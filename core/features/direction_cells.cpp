// Direction cells and their arcs (direction_cells.h).
#include "features/direction_cells.h"

#include <algorithm>
#include <cmath>

#include "features/frontal_projection.h"

namespace posesketch {
namespace {

// Floor division by kCellsPerArcCell, a power of two: an arithmetic shift
// (what GCC and Clang do to a negative value, and C++20 requires).
constexpr int kArcCellShift = 8;
static_assert(kCellsPerArcCell == 1u << kArcCellShift, "kCellsPerArcCell is 2^kArcCellShift");
inline long floor_div_cells(long a) { return a >> kArcCellShift; }

// The arc of arc cells from the one holding unwrapped cell `low` to the one
// holding `high`.
inline AngleArc arc_between(long low, long high) {
    AngleArc arc;  // the whole circle
    const long first = floor_div_cells(low), final = floor_div_cells(high);
    if (final - first + 1 >= AngleArc::kWholeCircle) return arc;
    arc.start = static_cast<std::uint8_t>(first & (kArcCells - 1));
    arc.extent = static_cast<std::uint8_t>(final - first + 1);
    return arc;
}

}  // namespace

DirectionCell direction_cell(double angle_deg) {
    if (std::isnan(angle_deg)) return kNoDirection;
    const double cell = std::floor(angle_deg / kDegreesPerCell);
    const double wrapped = cell - kDirectionCells * std::floor(cell / kDirectionCells);
    const auto kept = static_cast<DirectionCell>(static_cast<long>(wrapped) & (kDirectionCells - 1));
    return kept == kNoDirection ? DirectionCell(1) : kept;
}

std::array<DirectionCell, kBoneCount> frame_direction_cells(const BoneFrame& frame, UpAxis up) {
    const std::array<double, kBoneCount> angles = projected_bone_angles(frame, up);
    std::array<DirectionCell, kBoneCount> cells;
    for (int b = 0; b < kBoneCount; ++b) cells[b] = direction_cell(angles[b]);
    return cells;
}

AngleArc arc_of_cells(const DirectionCell* cells, std::size_t count, std::size_t stride) {
    if (count == 0 || cells[0] == kNoDirection) return AngleArc{};
    long unwrapped = cells[0], low = unwrapped, high = unwrapped;
    DirectionCell last = cells[0];
    for (std::size_t i = 1; i < count; ++i) {
        const DirectionCell c = cells[i * stride];
        if (c == kNoDirection) return AngleArc{};
        unwrapped += static_cast<std::int16_t>(static_cast<DirectionCell>(c - last));  // the shorter way round
        low = std::min(low, unwrapped);
        high = std::max(high, unwrapped);
        last = c;
    }
    return arc_between(low, high);
}

void arcs_of_rows(const DirectionCell* rows, std::size_t frames, AngleArc* arcs) {
    if (frames == 1) {  // most runs of a large set: one cell, one arc cell
        for (int b = 0; b < kBoneCount; ++b)
            arcs[b] = rows[b] == kNoDirection ? AngleArc{}
                                              : AngleArc{static_cast<std::uint8_t>(rows[b] / kCellsPerArcCell), 1};
        return;
    }
    // arc_of_cells of each bone, bone by bone with its state in registers
    // (most runs are a few frames long, and their rows stay in the cache from
    // the first bone to the last), except that a bone without a direction
    // somewhere is only marked: no early exit in the loop.
    for (int b = 0; b < kBoneCount; ++b) {
        if (frames == 0) {
            arcs[b] = AngleArc{};
            continue;
        }
        const DirectionCell* cell = rows + b;
        DirectionCell last = *cell;
        bool none = last == kNoDirection;
        long unwrapped = last, low = last, high = last;
        for (std::size_t f = 1; f < frames; ++f) {
            cell += kBoneCount;
            const DirectionCell c = *cell;
            none |= c == kNoDirection;
            unwrapped += static_cast<std::int16_t>(static_cast<DirectionCell>(c - last));  // the shorter way round
            low = std::min(low, unwrapped);
            high = std::max(high, unwrapped);
            last = c;
        }
        arcs[b] = none ? AngleArc{} : arc_between(low, high);
    }
}

}  // namespace posesketch
