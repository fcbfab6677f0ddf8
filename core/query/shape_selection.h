// The shape ranking's top of a level (METHOD §7's score; order:
// index/run_order.h): which of a level's matches fill the answer's open
// slots, appended in rank order, with their scores and closest frames.
//
// Every match competes on its score, but the run bounds (query/run_bounds.h)
// tell which can reach the top: matches are offered in increasing order of
// bound and scored in that order, until the bound cannot reach the last kept.
// The result is what scoring every match and sorting would keep.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "index/combination_index.h"
#include "index/segment_index.h"
#include "query/level_matches.h"
#include "query/run_bounds.h"
#include "query/search_options.h"
#include "query/shape_score.h"

namespace posesketch {

// What the shape ranking scores from: the drawing and the index's direction
// cells, and the frames of clips the index holds no cells of.
struct ShapeInputs {
    const RunBounds& bounds;
    const SegmentIndex& index;
    FrameSource& frames;
};

// The top `slots` full matches. Their bounds are computed for every run (two
// bytes each), but only the runs with the lowest are gathered and offered, in
// rounds: first those up to a little past the slots-th lowest bound, then, if
// the scores kept leave room, those up to what the last one kept scored.
// Only the allowed clips' runs are bounded and offered. Returns how many
// matches it scored.
long select_closest_full_matches(const ShapeInputs& in, const CombinationIndex& drawn_parts, const FullMatches& full,
                                 PartMask drawn, const DenseClipFilter& allowed, std::size_t slots,
                                 std::vector<SelectedResult>& out);

// The top `slots` matches of a partial level (reordered in place); returns
// how many it scored.
long select_closest_of_level(const ShapeInputs& in, LevelMatches& level, std::size_t slots,
                             std::vector<SelectedResult>& out);

}  // namespace posesketch
