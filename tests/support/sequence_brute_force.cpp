// Every chain enumerated (sequence_brute_force.h): no windows, no dynamic
// programming, no ordering by time before the end.
#include "sequence_brute_force.h"

#include <algorithm>
#include <cstddef>
#include <map>
#include <tuple>

namespace posesketch::search_testing {
namespace {

struct Tuple {
    std::vector<std::size_t> poses;
    int parts = 0;
    double score = 0.0;  // from the last pose back to the first
};

void extend(const std::vector<std::vector<SequencePose>>& poses, const SequenceGaps& gaps,
            const ClipFrameTime& frame_time, std::vector<std::size_t>& chain, std::vector<Tuple>& out) {
    const std::size_t i = chain.size();
    if (i == poses.size()) {
        Tuple t{chain, 0, poses.back()[chain.back()].score};
        for (std::size_t d = 0; d < poses.size(); ++d) t.parts += poses[d][chain[d]].matched_parts;
        for (std::size_t d = poses.size() - 1; d-- > 0;) t.score = poses[d][chain[d]].score + t.score;
        out.push_back(t);
        return;
    }
    for (std::size_t k = 0; k < poses[i].size(); ++k) {
        const SequencePose& p = poses[i][k];
        if (i > 0) {
            const SequencePose& q = poses[i - 1][chain[i - 1]];
            if (p.clip_id != q.clip_id || p.best_frame <= q.best_frame) continue;
            const double gap = static_cast<double>(p.best_frame - q.best_frame) * frame_time(p.clip_id);
            if (gap < gaps.min_s || gap > gaps.max_s) continue;
        }
        chain.push_back(k);
        extend(poses, gaps, frame_time, chain, out);
        chain.pop_back();
    }
}

}  // namespace

std::vector<SequenceResult> brute_force_sequences(const std::vector<std::vector<SequencePose>>& poses,
                                                  const SequenceGaps& gaps, long limit,
                                                  const ClipFrameTime& frame_time) {
    std::vector<Tuple> all;
    std::vector<std::size_t> chain;
    extend(poses, gaps, frame_time, chain, all);
    const std::size_t n = poses.size();
    // Poses 2..n by (best frame, run start), for "the one whose poses come earliest".
    const auto later_key = [&](const Tuple& t) {
        std::vector<std::pair<long, long>> key;
        for (std::size_t d = 1; d < n; ++d) key.emplace_back(poses[d][t.poses[d]].best_frame, poses[d][t.poses[d]].start_frame);
        return key;
    };
    std::map<std::size_t, Tuple> best_of_first;
    for (const Tuple& t : all) {
        auto it = best_of_first.find(t.poses[0]);
        if (it == best_of_first.end()) {
            best_of_first.emplace(t.poses[0], t);
            continue;
        }
        const Tuple& b = it->second;
        if (std::make_tuple(-t.parts, t.score, later_key(t)) < std::make_tuple(-b.parts, b.score, later_key(b)))
            it->second = t;
    }
    std::vector<Tuple> ranked;
    for (const auto& [first, t] : best_of_first) ranked.push_back(t);
    std::sort(ranked.begin(), ranked.end(), [&](const Tuple& a, const Tuple& b) {
        const SequencePose &x = poses[0][a.poses[0]], &y = poses[0][b.poses[0]];
        return std::make_tuple(-a.parts, a.score, x.clip_id, x.best_frame, x.start_frame) <
               std::make_tuple(-b.parts, b.score, y.clip_id, y.best_frame, y.start_frame);
    });
    std::vector<SequenceResult> rows;
    std::vector<std::vector<std::size_t>> taken;
    for (const Tuple& t : ranked) {
        if (static_cast<long>(rows.size()) >= limit) break;
        bool shared = false;
        for (const auto& kept : taken)
            for (std::size_t d = 0; d < n; ++d) shared = shared || kept[d] == t.poses[d];
        if (shared) continue;
        taken.push_back(t.poses);
        SequenceResult r;
        r.rank = static_cast<long>(rows.size()) + 1;
        r.clip_id = poses[0][t.poses[0]].clip_id;
        r.start_frame = poses[0][t.poses[0]].start_frame;
        r.end_frame = poses[n - 1][t.poses[n - 1]].end_frame;
        for (std::size_t d = 0; d < n; ++d) r.frames.push_back(poses[d][t.poses[d]].best_frame);
        r.score = t.score / static_cast<double>(n);
        r.matched_parts = t.parts;
        r.duration_s = static_cast<double>(r.end_frame - r.start_frame + 1) * frame_time(r.clip_id);
        rows.push_back(r);
    }
    return rows;
}

}  // namespace posesketch::search_testing
