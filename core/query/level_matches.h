// The matches of one level of a search (a number of matched parts), as the
// two rankings' selections take them (query/paper_selection.h,
// query/shape_selection.h), and the results they select.
//
// The full level is the combinations of the drawn parts' combination index
// whose keys are all candidates, each with its runs: found among the existing
// combinations, never by walking per-part lists. A partial level (k of the
// drawn parts) is the runs of every k-part subset with candidate keys, minus
// the frames where a drawn part outside the subset also has a candidate key
// (those belong to a higher level): each frame lands at one level only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "index/combination_index.h"
#include "index/segment_index.h"
#include "query/allowed_clips.h"
#include "query/candidates.h"
#include "query/run_bounds.h"
#include "rig/roles.h"

namespace posesketch {

// A combination of the drawn parts whose keys are all candidates, and its
// number of runs of at least min_frames: the first that many of its runs are
// full matches, and that number is their frequency.
struct MatchingCombination {
    const Combination* combination;
    long run_count;
};

// Frequencies count every clip; only the allowed clips' runs are returned.
struct FullMatches {
    std::vector<MatchingCombination> combinations;  // in key order
    long run_count = 0;                             // summed over them
    long allowed_count = 0;                         // of those, the runs of allowed clips
};
FullMatches full_matches(const CombinationIndex& drawn_parts, const CandidateKeys& candidates, long min_frames,
                         const DenseClipFilter& allowed);

// A match not yet known to be kept: a partial match, or a full match while
// the shape ranking selects. `group` numbers its combination within the
// level (MatchTable); `bound` is the shape ranking's lower bound on its score,
// in arc cells (query/run_bounds.h), 0 for the paper's ranking.
struct CandidateRun {
    std::uint32_t clip;  // dense clip number
    std::int32_t start_frame, end_frame;
    std::uint32_t group;
    std::uint16_t bound;
};

// Per group of a level: its frequency (its number of matches) and its parts.
struct MatchTable {
    std::vector<long> frequency;
    std::vector<PartMask> parts;
};

struct LevelMatches {
    std::vector<CandidateRun> runs;
    MatchTable groups;
};

// The full level's matches of allowed clips as a LevelMatches (bounds 0): for
// a selection that scores every match (query/viewed_selection.h).
LevelMatches full_level(const CombinationIndex& drawn_parts, const FullMatches& full, PartMask drawn,
                        const DenseClipFilter& allowed);

// The partial levels of one search, enumerated one at a time from the top.
// With bounds (the shape ranking) every match carries its bound: its run's,
// plus, for each drawn part outside the subset, that part's bones' bound from
// its segments over the match's frames. Frequencies count every clip; only
// the allowed clips' matches are returned.
class PartialLevels {
public:
    PartialLevels(const SegmentIndex& index, const CandidateKeys& candidates, long min_frames,
                  const RunBounds* bounds, const DenseClipFilter& allowed);
    // Every match with exactly `level` matched parts (0 < level < the drawn parts).
    LevelMatches matches(int level);

private:
    void split_run(const CombinationRun& run, PartMask subset, std::uint32_t group, std::uint16_t run_bound,
                   std::vector<CandidateRun>& out);

    const SegmentIndex& index_;
    const CandidateKeys& candidates_;
    long min_frames_;
    const RunBounds* bounds_;
    const DenseClipFilter& allowed_;
    std::vector<const Combination*> found_;                            // scratch: one subset's combinations
    std::vector<std::pair<std::int32_t, std::int32_t>> covered_;      // scratch: frames a higher level takes
    std::vector<std::uint16_t> run_bounds_;                            // scratch: one combination's runs
};

// A result chosen for the answer, before search.cpp turns it into a row.
struct SelectedResult {
    PartMask parts;
    std::uint32_t clip;  // dense clip number
    std::int32_t start_frame, end_frame;
    long frequency;
    double score;     // NaN until scored
    long best_frame;  // the middle frame until scored
};
SelectedResult unscored_result(PartMask parts, std::uint32_t clip, std::int32_t start_frame, std::int32_t end_frame,
                               long frequency);

}  // namespace posesketch
