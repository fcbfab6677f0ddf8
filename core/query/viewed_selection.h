// The shape ranking's top of a level when the drawing is seen from another
// view than the front, or over a range of views (METHOD §7): the direction
// cells an index holds are frontal projections, which keep no depth, so
// every match is scored from its frames' vectors (query/view_score.h) and
// no run bound rules any out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "index/segment_index.h"
#include "query/level_matches.h"
#include "query/search_options.h"
#include "query/view_score.h"

namespace posesketch {

// The frame of frames [start_frame, end_frame] of a clip that fits the
// drawing best over its views, the earliest on ties; with `fine` false, by
// the sifted score only (ViewedDrawing::coarse_fit). `buffer` is reused
// between calls. Throws InconsistentIndex when the frames lack some of them.
struct ViewedFit {
    double score;
    long best_frame;
};
ViewedFit closest_viewed_frame(const ViewedDrawing& viewed, FrameSource& frames, std::int64_t clip_id,
                               long start_frame, long end_frame, bool fine, std::vector<BoneFrame>& buffer);

// The top `slots` matches of a level (full_level or a partial one), appended
// in rank order with their scores and best frames (the earliest on ties).
// Over a range of views every frame is first sifted at views 10° apart (a
// score never below the finer one), and only the matches that sift best, a
// few times the slots, are scored finely; the rest keep their sifted score,
// which ranks them no higher than they would be. Returns how many matches it
// scored. Throws InconsistentIndex when the frames lack some of a match's.
long select_viewed(const ViewedDrawing& viewed, const SegmentIndex& index, FrameSource& frames,
                   const LevelMatches& level, std::size_t slots, std::vector<SelectedResult>& out);

}  // namespace posesketch
