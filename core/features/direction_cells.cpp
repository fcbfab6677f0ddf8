// Direction cells and their arcs (direction_cells.h).
#include "features/direction_cells.h"

#include <algorithm>
#include <cmath>

#include "features/frontal_projection.h"

namespace posesketch {
namespace {

long floor_div(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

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
    AngleArc arc;  // the whole circle
    if (count == 0 || cells[0] == kNoDirection) return arc;
    long unwrapped = cells[0], low = unwrapped, high = unwrapped;
    DirectionCell last = cells[0];
    for (std::size_t i = 1; i < count; ++i) {
        const DirectionCell c = cells[i * stride];
        if (c == kNoDirection) return arc;
        unwrapped += static_cast<std::int16_t>(static_cast<DirectionCell>(c - last));  // the shorter way round
        low = std::min(low, unwrapped);
        high = std::max(high, unwrapped);
        last = c;
    }
    const long first = floor_div(low, kCellsPerArcCell), final = floor_div(high, kCellsPerArcCell);
    if (final - first + 1 >= AngleArc::kWholeCircle) return arc;
    arc.start = static_cast<std::uint8_t>(first & (kArcCells - 1));
    arc.extent = static_cast<std::uint8_t>(final - first + 1);
    return arc;
}

}  // namespace posesketch
