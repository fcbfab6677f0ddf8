#include "shape_score.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "frontal_projection.h"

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

void DrawingCells::run_bounds(const int* drawn, const std::uint8_t* const* starts,
                              const std::uint8_t* const* extents, int bones, std::size_t n,
                              std::uint16_t* sums) const {
    for (std::size_t r = 0; r < n; r += kRunBlock) {
        std::uint16_t block[kRunBlock] = {};
        for (int j = 0; j < bones; ++j) {
            const std::uint8_t cell = arc_cell(drawn[j]);
            const std::uint8_t* s = starts[j] + r;
            const std::uint8_t* e = extents[j] + r;
            for (std::size_t k = 0; k < kRunBlock; ++k)
                block[k] = static_cast<std::uint16_t>(block[k] + arc_distance(cell, s[k], e[k]));
        }
        std::memcpy(sums + r, block, sizeof block);
    }
}

DrawingCells::DrawingCells(const Sketch& sketch) {
    constexpr double kUnitsPerRadian = 4294967296.0 / (2.0 * 3.14159265358979323846);
    int drawn = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = sketch.bone(static_cast<Bone>(b));
        if (!d) continue;
        ++drawn;
        if (d->x == 0.0 && d->y == 0.0) {  // no direction: 90° from everything
            no_length_ += kRightAngleUnits;
            continue;
        }
        // atan2 in (-pi, pi], as a fraction of a turn in [0, 2^32).
        double turn = std::floor(std::atan2(d->y, d->x) * kUnitsPerRadian);
        if (turn < 0) turn += 4294967296.0;
        bone_[count_] = b;
        units_[count_] = static_cast<std::uint32_t>(std::min(turn, 4294967295.0));
        ++count_;
    }
    degrees_per_unit_ = drawn ? kDegreesPerUnit / drawn : 0.0;
}

}  // namespace posesketch
