// Direction cells and their arcs (direction_cells.h).
#include "features/direction_cells.h"

#include <algorithm>
#include <cmath>

#include "features/frontal_projection.h"

namespace posesketch {
namespace {

long floor_div(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The arc of arc cells from the one holding unwrapped cell `low` to the one
// holding `high`.
AngleArc arc_between(long low, long high) {
    AngleArc arc;  // the whole circle
    const long first = floor_div(low, kCellsPerArcCell), final = floor_div(high, kCellsPerArcCell);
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
    // arc_of_cells bone by bone, the bones side by side (the compiler's
    // vectors): a bone without a direction somewhere is marked and its
    // unwrapping, meaningless from there on, ignored.
    if (frames == 1) {  // most runs of a large set: one cell, one arc cell
        for (int b = 0; b < kBoneCount; ++b)
            arcs[b] = rows[b] == kNoDirection ? AngleArc{}
                                              : AngleArc{static_cast<std::uint8_t>(rows[b] / kCellsPerArcCell), 1};
        return;
    }
    std::int64_t unwrapped[kBoneCount], low[kBoneCount], high[kBoneCount];
    std::uint16_t last[kBoneCount];
    std::uint8_t none[kBoneCount];
    for (int b = 0; b < kBoneCount; ++b) {
        const DirectionCell c = frames ? rows[b] : kNoDirection;
        unwrapped[b] = low[b] = high[b] = c;
        last[b] = c;
        none[b] = c == kNoDirection;
    }
    for (std::size_t f = 1; f < frames; ++f) {
        const DirectionCell* row = rows + f * kBoneCount;
        for (int b = 0; b < kBoneCount; ++b) {
            const DirectionCell c = row[b];
            none[b] |= c == kNoDirection;
            unwrapped[b] += static_cast<std::int16_t>(static_cast<DirectionCell>(c - last[b]));
            low[b] = std::min(low[b], unwrapped[b]);
            high[b] = std::max(high[b], unwrapped[b]);
            last[b] = c;
        }
    }
    for (int b = 0; b < kBoneCount; ++b) arcs[b] = none[b] ? AngleArc{} : arc_between(low[b], high[b]);
}

}  // namespace posesketch
