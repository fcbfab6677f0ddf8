// The order of a search's rows: more matched parts first (full matches before
// partial ones), then within a level the ranking's order (index/run_order.h,
// where it is written once).
#pragma once

#include <cmath>

#include "index/run_order.h"
#include "query/search_options.h"

namespace posesketch {

// Whether row a ranks strictly before row b. A missing score (NaN: no
// FrameSource) sorts after every real one in the shape ranking's order.
inline bool ranks_before(const SearchResult& a, const SearchResult& b, RankMode mode) {
    if (a.matched_parts != b.matched_parts) return a.matched_parts > b.matched_parts;
    const RunPlace pa{a.clip_id, a.start_frame, a.end_frame - a.start_frame + 1};
    const RunPlace pb{b.clip_id, b.start_frame, b.end_frame - b.start_frame + 1};
    if (mode == RankMode::paper) return paper_before(a.frequency, pa, b.frequency, pb);
    const bool a_scored = !std::isnan(a.score), b_scored = !std::isnan(b.score);
    if (a_scored != b_scored) return a_scored;
    return shape_before(a_scored ? a.score : 0.0, pa, b_scored ? b.score : 0.0, pb);
}

}  // namespace posesketch
