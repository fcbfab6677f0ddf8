// The paper's ranking's top of a level (METHOD §5; order: index/run_order.h):
// which of a level's matches fill the answer's open slots, appended in rank
// order. Needs no frames: frequency and duration decide.
#pragma once

#include <cstddef>
#include <vector>

#include "index/combination_index.h"
#include "query/level_matches.h"
#include "rig/roles.h"

namespace posesketch {

// The top `slots` full matches. Their frequencies are the run counts of their
// combinations, so whole combinations of higher frequency come before any of
// lower: only the tier of equal frequency where `slots` runs out needs its
// runs compared, and then only each combination's longest (the index keeps
// them longest first). Only the allowed clips' runs are taken.
void select_paper_full_matches(const CombinationIndex& drawn_parts, const FullMatches& full, PartMask drawn,
                               const DenseClipFilter& allowed, std::size_t slots, std::vector<SelectedResult>& out);

// The top `slots` matches of a partial level (reordered in place).
void select_paper_level(LevelMatches& level, std::size_t slots, std::vector<SelectedResult>& out);

}  // namespace posesketch
