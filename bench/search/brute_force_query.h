// The baseline the search is measured against: plain SQL over frame_keys that
// answers the full-match question of a drawing. Each drawn part must have one
// of its candidate keys (an IN list), and the matching frames are grouped into
// maximal runs of consecutive frames with unchanged keys (frame minus its row
// number within the clip and keys is constant along such a run). With no
// minimum segment duration in the index, its rows are exactly the search's
// full matches.
#pragma once

#include <string>

#include "features/index_config.h"
#include "query/sketch.h"

namespace posesketch::search_bench {

// SELECT clip_id, start_frame, end_frame, one row per full match.
std::string brute_force_full_matches_sql(const Sketch& sketch, const IndexConfig& config, double tolerance_deg);

}  // namespace posesketch::search_bench
