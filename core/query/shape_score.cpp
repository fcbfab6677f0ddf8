// A drawing scored against direction cells (shape_score.h).
#include "query/shape_score.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace posesketch {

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
