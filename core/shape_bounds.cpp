#include "shape_bounds.h"

#include <algorithm>
#include <cmath>

namespace posesketch {
namespace {

long floor_div(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

DirectionCell direction_cell(double angle_deg) {
    if (std::isnan(angle_deg)) return 0;
    const double cell = std::floor(angle_deg / kDegreesPerCell);
    const double wrapped = cell - kDirectionCells * std::floor(cell / kDirectionCells);
    return static_cast<DirectionCell>(static_cast<long>(wrapped) & (kDirectionCells - 1));
}

AngleArc arc_of_cells(const DirectionCell* cells, std::size_t count, std::size_t stride) {
    AngleArc arc;  // the whole circle
    if (count == 0 || cells[0] == 0) return arc;
    long unwrapped = cells[0], low = unwrapped, high = unwrapped;
    DirectionCell last = cells[0];
    for (std::size_t i = 1; i < count; ++i) {
        const DirectionCell c = cells[i * stride];
        if (c == 0) return arc;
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

DrawingBounds::DrawingBounds(const Sketch& sketch) {
    int drawn = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = sketch.bone(static_cast<Bone>(b));
        if (!d) continue;
        ++drawn;
        // A drawn bone of no length is 90° from everything: it bounds nothing.
        if (d->x == 0.0 && d->y == 0.0) continue;
        bone_[count_] = b;
        cell_[count_] = direction_cell(std::atan2(d->y, d->x) * 180.0 / 3.14159265358979323846);
        arc_cell_[count_] = static_cast<std::uint8_t>(cell_[count_] / kCellsPerArcCell);
        ++count_;
    }
    drawn_ = drawn;
    degrees_per_cell_ = drawn ? kDegreesPerCell / drawn : 0.0;
}

}  // namespace posesketch
