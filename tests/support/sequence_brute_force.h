// The join of sequence_join.h written out by enumeration: every chain of one
// pose per drawing, its first pose's best chain, the ranking, and the chains
// that share no pose with a better one. Shared by the join's test and the
// sequence search's (tests/core/query/).
#pragma once

#include <vector>

#include "query/sequence_join.h"

namespace posesketch::search_testing {

std::vector<SequenceResult> brute_force_sequences(const std::vector<std::vector<SequencePose>>& poses,
                                                  const SequenceGaps& gaps, long limit,
                                                  const ClipFrameTime& frame_time);

}  // namespace posesketch::search_testing
