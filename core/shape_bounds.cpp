#include "shape_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace posesketch {
namespace {

constexpr int kCap = kDirectionCells / 4;  // 90°

// A direction x of cell [d, d+1) counter-clockwise past the start of an arc
// [0, e] lies at least d - e past its end and more than 255 - d before its start.
struct DistanceTable {
    ArcDistanceTable distance;
    DistanceTable() {
        for (int e = 0; e < kDirectionCells; ++e)
            for (int d = 0; d < kDirectionCells; ++d) {
                const int apart = (e == AngleArc::kWholeCircle || d <= e) ? 0 : std::min(d - e, kDirectionCells - 1 - d);
                distance[e][d] = static_cast<std::uint8_t>(std::min(apart, kCap));
            }
    }
};

}  // namespace

std::uint8_t direction_cell(double angle_deg) {
    if (std::isnan(angle_deg)) return 0;
    const double cell = std::floor(angle_deg / kDegreesPerCell);
    const double wrapped = cell - kDirectionCells * std::floor(cell / kDirectionCells);
    return static_cast<std::uint8_t>(static_cast<int>(wrapped) & (kDirectionCells - 1));
}

AngleArc arc_of_cells(const std::uint8_t* cells, std::size_t count, std::size_t stride) {
    AngleArc arc;  // the whole circle
    if (count == 0) return arc;
    int unwrapped = 0, low = 0, high = 0;
    std::uint8_t last = cells[0];
    for (std::size_t i = 1; i < count; ++i) {
        const std::uint8_t c = cells[i * stride];
        // The shorter way round from the last cell: -128..127 cells.
        int step = (c - last) & (kDirectionCells - 1);
        if (step >= kDirectionCells / 2) step -= kDirectionCells;
        unwrapped += step;
        low = std::min(low, unwrapped);
        high = std::max(high, unwrapped);
        last = c;
    }
    const int extent = high - low + 1;  // cells low..high, each one cell wide
    if (extent >= AngleArc::kWholeCircle) return arc;
    arc.start = static_cast<std::uint8_t>((cells[0] + low) & (kDirectionCells - 1));
    arc.extent = static_cast<std::uint8_t>(extent);
    return arc;
}

const ArcDistanceTable& arc_distance_table() {
    static const DistanceTable table;
    return table.distance;
}

DrawingBounds::DrawingBounds(const Sketch& sketch) : table_(arc_distance_table()) {
    int drawn = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = sketch.bone(static_cast<Bone>(b));
        if (!d) continue;
        ++drawn;
        // A drawn bone of no length is 90° from everything: it bounds nothing.
        if (d->x == 0.0 && d->y == 0.0) continue;
        bone_[count_] = b;
        cell_[count_++] = direction_cell(std::atan2(d->y, d->x) * 180.0 / 3.14159265358979323846);
    }
    degrees_per_cell_ = drawn ? kDegreesPerCell / drawn : 0.0;
}

}  // namespace posesketch
