// The order of search results within one level (METHOD §5), written once:
// the combination index keeps its runs in the paper's order, the two
// rankings select by it, and query/result_order.h orders finished rows by it.
//
//  - the paper's ranking: frequency descending (more common poses first),
//    then duration descending (longer first);
//  - the shape ranking: the shape score ascending (closest to the drawing
//    first);
// both then earlier in the database: clip, then start frame. The index's
// dense clip numbers keep the clip_id order, so that the same functions order
// runs by dense number and rows by clip_id.
#pragma once

#include <cstdint>

namespace posesketch {

// Where a run or result lies: its clip (clip_id, or the index's dense
// number), first frame and length in frames.
struct RunPlace {
    std::int64_t clip;
    long start_frame;
    long frame_count;
};

constexpr bool earlier_in_database(const RunPlace& a, const RunPlace& b) {
    if (a.clip != b.clip) return a.clip < b.clip;
    return a.start_frame < b.start_frame;
}

// The paper's order within a level.
constexpr bool paper_before(long frequency_a, const RunPlace& a, long frequency_b, const RunPlace& b) {
    if (frequency_a != frequency_b) return frequency_a > frequency_b;
    if (a.frame_count != b.frame_count) return a.frame_count > b.frame_count;
    return earlier_in_database(a, b);
}

// The shape ranking's order within a level, for scores of any ordered type
// (ScoreUnits while selecting, degrees in a row: the same order).
template <typename Score>
constexpr bool shape_before(Score score_a, const RunPlace& a, Score score_b, const RunPlace& b) {
    if (score_a != score_b) return score_a < score_b;
    return earlier_in_database(a, b);
}

}  // namespace posesketch
