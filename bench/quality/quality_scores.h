// How a ranked result list is scored against the frame a query was drawn from.
//
// Pose level: a result is a hit when it is from the query's clip and its range
// contains the source frame or a frame within ±window of it; a result is a
// shape hit when its best frame's bones lie, on average, within
// kShapeHitDeg of the drawing. Label level: precision@k of results from other
// clips that carry the query clip's content label.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace posesketch::quality {

// One result, whatever produced it. clip is the corpus index of the clip.
struct RankedResult {
    int clip = -1;
    long start_frame = 0;
    long end_frame = 0;  // inclusive
    long best_frame = 0;
    int matched_parts = 0;
    bool mirrored = false;  // found through the drawing's mirror ("mirror": true)
    double score = 0.0;     // the search's own score (sketch_search's score column)
    double best_frame_distance_deg = 0.0;  // shape distance of best_frame to the drawing
};

struct QueryTarget {
    int clip = -1;
    long frame = 0;
    long window_frames = 0;  // frames within ±window of `frame` count as the pose
};

constexpr double kHitWindowSeconds = 0.25;
constexpr double kShapeHitDeg = 20.0;

// round(0.25 s / frame_time), at least 0.
long hit_window_frames(double frame_time);

bool is_pose_hit(const RankedResult& result, const QueryTarget& target);
bool is_shape_hit(const RankedResult& result);

// 1-based rank of the first hit among the first `depth` results, 0 for none.
int first_pose_hit(const std::vector<RankedResult>& results, const QueryTarget& target, int depth);
int first_shape_hit(const std::vector<RankedResult>& results, int depth);

// Results among the first `depth` that come from another clip than the
// query's and carry its label, divided by depth (missing results count as
// misses). labels[clip] is empty for an unlabelled clip; the query's label
// must not be empty.
double label_precision(const std::vector<RankedResult>& results, const QueryTarget& target,
                       const std::vector<std::string>& labels, int depth);

// The same for a given label (not empty): results among the first `depth`
// from a clip other than query_clip that carries `wanted`, divided by depth.
double label_precision(const std::vector<RankedResult>& results, int query_clip, const std::string& wanted,
                       const std::vector<std::string>& labels, int depth);

// The first `count` results, passing over any whose best frame lies within
// window_frames[clip] of the best frame of a result already kept from the
// same clip: the rule the nearest-neighbour scan applies to frames, applied to
// a ranked list (results that show the same moment again).
std::vector<RankedResult> distinct_results(const std::vector<RankedResult>& results,
                                           const std::vector<long>& window_frames, int count);

// Running hit@1/@5/@10 and mean reciprocal rank (over the first 10: a query
// without a hit there adds 0).
struct RankTally {
    long queries = 0;
    long within[3] = {0, 0, 0};  // first hit within 1, 5, 10
    double reciprocal_rank_sum = 0.0;

    void add(int first_hit_rank);
    double hit_at(int k) const;  // k in {1, 5, 10}, as a fraction
    double mean_reciprocal_rank() const;
};

}  // namespace posesketch::quality
