// The in-time join of a sequence search (METHOD §7, query/sequence.h): each
// drawing's candidate poses, from its own search, joined clip by clip into
// chains whose consecutive best frames lie within the gap bounds, then ranked.
// Pure: it sees no index and no drawing, only the poses and the clips' frame
// times, so that it can be tested alone.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace posesketch {

// One drawing's match, as its search returned it: a run of frames of a clip,
// its best frame and that frame's score (lower is closer).
struct SequencePose {
    std::int64_t clip_id = 0;
    long start_frame = 0;
    long end_frame = 0;
    long best_frame = 0;
    double score = 0.0;
    int matched_parts = 0;
};

struct SequenceResult {
    long rank = 0;  // 1-based
    std::int64_t clip_id = 0;
    long start_frame = 0;  // the first pose's run start
    long end_frame = 0;    // the last pose's run end
    std::vector<long> frames;  // each drawing's best frame, in drawing order
    double score = 0.0;    // the mean of the poses' scores
    int matched_parts = 0;  // the poses' matched parts added up
    double duration_s = 0.0;  // (end_frame - start_frame + 1) frames
};

struct SequenceGaps {
    double min_s = 0.0;
    double max_s = 1.0;
};

// Seconds per frame of a clip.
using ClipFrameTime = std::function<double(std::int64_t clip_id)>;

// poses[i] holds drawing i's candidates (any order, each a distinct run). A
// chain takes one pose of every drawing in one clip such that, for each two
// consecutive drawings, the later best frame b' follows the earlier b
// (b' > b) with min_s <= (b' - b) * frame_time <= max_s. A chain ranks before
// another by more matched parts (summed), then a lower score (summed from the
// last pose back to the first, then divided by the drawing count), then the
// lower clip_id, then the earlier first pose (best frame, then run start).
//
// Each first pose keeps only its best chain (among equals, the one whose
// poses come earliest, pose by pose). In rank order those chains are then
// kept while none of their poses is in a chain kept before (one occurrence
// per run of each drawing), up to `limit`. O(sum over clips of the poses'
// count times the poses of the next drawing within max_s of each).
std::vector<SequenceResult> join_sequences(const std::vector<std::vector<SequencePose>>& poses,
                                           const SequenceGaps& gaps, long limit,
                                           const ClipFrameTime& frame_time);

}  // namespace posesketch
