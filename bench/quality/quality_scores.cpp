#include "quality_scores.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace posesketch::quality {

long hit_window_frames(double frame_time) {
    if (!(frame_time > 0.0)) throw std::invalid_argument("hit window: frame time must be positive");
    return std::lround(kHitWindowSeconds / frame_time);
}

bool is_pose_hit(const RankedResult& result, const QueryTarget& target) {
    return result.clip == target.clip && result.start_frame - target.window_frames <= target.frame &&
           target.frame <= result.end_frame + target.window_frames;
}

bool is_shape_hit(const RankedResult& result) {
    return result.best_frame_distance_deg <= kShapeHitDeg;
}

int first_pose_hit(const std::vector<RankedResult>& results, const QueryTarget& target, int depth) {
    const int n = std::min<int>(depth, static_cast<int>(results.size()));
    for (int i = 0; i < n; ++i)
        if (is_pose_hit(results[i], target)) return i + 1;
    return 0;
}

int first_shape_hit(const std::vector<RankedResult>& results, int depth) {
    const int n = std::min<int>(depth, static_cast<int>(results.size()));
    for (int i = 0; i < n; ++i)
        if (is_shape_hit(results[i])) return i + 1;
    return 0;
}

double label_precision(const std::vector<RankedResult>& results, const QueryTarget& target,
                       const std::vector<std::string>& labels, int depth) {
    const std::string& wanted = labels.at(static_cast<std::size_t>(target.clip));
    if (wanted.empty()) throw std::invalid_argument("label precision: the query's clip has no label");
    return label_precision(results, target.clip, wanted, labels, depth);
}

double label_precision(const std::vector<RankedResult>& results, int query_clip, const std::string& wanted,
                       const std::vector<std::string>& labels, int depth) {
    if (depth < 1) throw std::invalid_argument("label precision: depth must be at least 1");
    if (wanted.empty()) throw std::invalid_argument("label precision: no label to look for");
    const int n = std::min<int>(depth, static_cast<int>(results.size()));
    int relevant = 0;
    for (int i = 0; i < n; ++i) {
        const int clip = results[i].clip;
        if (clip != query_clip && labels.at(static_cast<std::size_t>(clip)) == wanted) ++relevant;
    }
    return static_cast<double>(relevant) / depth;
}

std::vector<RankedResult> distinct_results(const std::vector<RankedResult>& results,
                                           const std::vector<long>& window_frames, int count) {
    std::vector<RankedResult> kept;
    for (const auto& r : results) {
        if (static_cast<int>(kept.size()) >= count) break;
        const long window = window_frames.at(static_cast<std::size_t>(r.clip));
        bool repeats = false;
        for (const auto& k : kept)
            repeats = repeats || (k.clip == r.clip && std::labs(k.best_frame - r.best_frame) < window);
        if (!repeats) kept.push_back(r);
    }
    return kept;
}

void RankTally::add(int first_hit_rank) {
    ++queries;
    if (first_hit_rank < 1) return;
    if (first_hit_rank <= 1) ++within[0];
    if (first_hit_rank <= 5) ++within[1];
    if (first_hit_rank <= 10) {
        ++within[2];
        reciprocal_rank_sum += 1.0 / first_hit_rank;
    }
}

double RankTally::hit_at(int k) const {
    const int slot = k == 1 ? 0 : k == 5 ? 1 : k == 10 ? 2 : -1;
    if (slot < 0) throw std::invalid_argument("hit_at: k must be 1, 5 or 10");
    return queries ? static_cast<double>(within[slot]) / queries : 0.0;
}

double RankTally::mean_reciprocal_rank() const {
    return queries ? reciprocal_rank_sum / queries : 0.0;
}

}  // namespace posesketch::quality
