// The shape ranking's lower bounds on the scores of runs of frames, in arc
// cells (query/shape_score.h): from the arcs the combination index keeps for
// its runs, and, for a part outside a run's own set, from the arcs of that
// part's segments. A bound never exceeds the score of any frame of the run,
// so that a run whose bound passes the last kept score needs no scoring.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "index/combination_index.h"
#include "index/segment_index.h"
#include "query/shape_score.h"
#include "rig/roles.h"

namespace posesketch {

class RunBounds {
public:
    RunBounds(const DrawingCells& drawing, const SegmentIndex& index);

    const DrawingCells& drawing() const { return drawing_; }

    // The drawn bones with arcs in a combination index (a drawn bone of a
    // part not wholly drawn has none), as DrawingCells numbers them.
    struct ArcBones {
        std::array<int, kBoneCount> drawn{};
        int count = 0;
    };
    ArcBones arc_bones(const CombinationIndex& combos) const;

    // The bounds of a combination's first n runs into out[0, n); out must
    // have room for a block more (DrawingCells::run_bounds).
    void of_runs(const CombinationIndex& combos, const ArcBones& bones, const Combination& c, std::size_t n,
                 std::uint16_t* out) const;

    // Whether part q has drawn bones of some length, which of_segments bounds.
    bool bounds_part(int q) const { return part_bones_[q].count > 0; }
    // The least arc distance of the drawn bones of part q to the arcs of its
    // segments over frames [lo, hi] of a clip: a bound on those bones' share
    // of any of those frames' scores. 0 where a frame has no segment of q.
    unsigned of_segments(int q, std::uint32_t clip, std::int32_t lo, std::int32_t hi) const;

private:
    const DrawingCells& drawing_;
    const SegmentIndex& index_;
    // Per part, its drawn bones of some length (as DrawingCells numbers them)
    // and their places in part_bones: what the part's segments' arcs bound.
    struct PartBones {
        int count = 0;
        std::array<int, 2> drawn{}, place{};
    };
    std::array<PartBones, kPartCount> part_bones_{};
};

}  // namespace posesketch
