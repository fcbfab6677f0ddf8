// The in-time join of a sequence search (sequence_join.h): per clip, the
// poses of each drawing in order of best frame; from the last drawing back
// to the first, each pose's best chain to the end, found in the window of the
// next drawing's poses that its gap bounds allow (the window's start moves
// only forward: two pointers); then each first pose's chain, ranked, and the
// chains that share no pose with a better one.
#include "query/sequence_join.h"

#include <algorithm>
#include <cstddef>
#include <tuple>

namespace posesketch {
namespace {

// A chain's total from some pose to the last drawing.
struct Total {
    int parts = 0;
    double score = 0.0;
};

bool better(const Total& a, const Total& b) {
    if (a.parts != b.parts) return a.parts > b.parts;
    return a.score < b.score;
}

struct Chain {
    Total total;
    std::int64_t clip_id;
    double frame_time;
    std::vector<std::size_t> poses;  // an index into poses[i] for each drawing i
};

// The indices of one drawing's poses, ordered by clip, best frame, run start.
std::vector<std::size_t> by_clip_and_time(const std::vector<SequencePose>& poses) {
    std::vector<std::size_t> order(poses.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const SequencePose &x = poses[a], &y = poses[b];
        return std::tie(x.clip_id, x.best_frame, x.start_frame) < std::tie(y.clip_id, y.best_frame, y.start_frame);
    });
    return order;
}

// Each first pose's best chain in one clip; `at[i]` the clip's poses of
// drawing i, in order of best frame.
void chains_of_clip(const std::vector<std::vector<SequencePose>>& poses,
                    const std::vector<std::vector<std::size_t>>& at, const SequenceGaps& gaps,
                    std::int64_t clip_id, double frame_time, std::vector<Chain>& out) {
    const std::size_t n = poses.size();
    // best[i][k], next[i][k]: the best chain from the k-th pose of drawing i on.
    std::vector<std::vector<Total>> best(n);
    std::vector<std::vector<long>> next(n);  // -1: no chain (or the last drawing)
    std::vector<std::vector<bool>> chained(n);
    for (std::size_t i = n; i-- > 0;) {
        const auto& mine = at[i];
        best[i].resize(mine.size());
        next[i].assign(mine.size(), -1);
        chained[i].assign(mine.size(), false);
        std::size_t lo = 0;
        for (std::size_t k = 0; k < mine.size(); ++k) {
            const SequencePose& p = poses[i][mine[k]];
            if (i + 1 == n) {
                best[i][k] = {p.matched_parts, p.score};
                chained[i][k] = true;
                continue;
            }
            const auto& theirs = at[i + 1];
            const auto gap = [&](std::size_t j) {
                return static_cast<double>(poses[i + 1][theirs[j]].best_frame - p.best_frame) * frame_time;
            };
            while (lo < theirs.size() &&
                   (poses[i + 1][theirs[lo]].best_frame <= p.best_frame || gap(lo) < gaps.min_s))
                ++lo;
            for (std::size_t j = lo; j < theirs.size() && gap(j) <= gaps.max_s; ++j) {
                if (!chained[i + 1][j]) continue;
                const Total t{p.matched_parts + best[i + 1][j].parts, p.score + best[i + 1][j].score};
                if (!chained[i][k] || better(t, best[i][k])) {
                    best[i][k] = t;
                    next[i][k] = static_cast<long>(j);
                    chained[i][k] = true;
                }
            }
        }
    }
    for (std::size_t k = 0; k < at[0].size(); ++k) {
        if (!chained[0][k]) continue;
        Chain c{best[0][k], clip_id, frame_time, {}};
        long j = static_cast<long>(k);
        for (std::size_t i = 0; i < n; ++i) {
            c.poses.push_back(at[i][static_cast<std::size_t>(j)]);
            j = next[i][static_cast<std::size_t>(j)];
        }
        out.push_back(std::move(c));
    }
}

}  // namespace

std::vector<SequenceResult> join_sequences(const std::vector<std::vector<SequencePose>>& poses,
                                           const SequenceGaps& gaps, long limit,
                                           const ClipFrameTime& frame_time) {
    const std::size_t n = poses.size();
    if (n == 0 || limit < 1) return {};
    std::vector<std::vector<std::size_t>> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = by_clip_and_time(poses[i]);

    // Clip by clip, in the order of the first drawing's poses: the other
    // drawings' poses of that clip found by binary search.
    std::vector<Chain> chains;
    std::vector<std::vector<std::size_t>> at(n);
    for (std::size_t begin = 0; begin < order[0].size();) {
        const std::int64_t clip = poses[0][order[0][begin]].clip_id;
        std::size_t end = begin;
        while (end < order[0].size() && poses[0][order[0][end]].clip_id == clip) ++end;
        at[0].assign(order[0].begin() + static_cast<long>(begin), order[0].begin() + static_cast<long>(end));
        bool everywhere = true;
        for (std::size_t i = 1; i < n && everywhere; ++i) {
            const auto of_clip = [&](std::size_t k, std::int64_t c) { return poses[i][k].clip_id < c; };
            const auto first = std::lower_bound(order[i].begin(), order[i].end(), clip, of_clip);
            auto last = first;
            while (last != order[i].end() && poses[i][*last].clip_id == clip) ++last;
            at[i].assign(first, last);
            everywhere = !at[i].empty();
        }
        if (everywhere) chains_of_clip(poses, at, gaps, clip, frame_time(clip), chains);
        begin = end;
    }

    std::sort(chains.begin(), chains.end(), [&](const Chain& a, const Chain& b) {
        if (better(a.total, b.total)) return true;
        if (better(b.total, a.total)) return false;
        const SequencePose &x = poses[0][a.poses[0]], &y = poses[0][b.poses[0]];
        return std::tie(a.clip_id, x.best_frame, x.start_frame) < std::tie(b.clip_id, y.best_frame, y.start_frame);
    });

    std::vector<std::vector<bool>> used(n);
    for (std::size_t i = 0; i < n; ++i) used[i].assign(poses[i].size(), false);
    std::vector<SequenceResult> rows;
    for (const Chain& c : chains) {
        if (static_cast<long>(rows.size()) >= limit) break;
        bool shared = false;
        for (std::size_t i = 0; i < n && !shared; ++i) shared = used[i][c.poses[i]];
        if (shared) continue;
        SequenceResult r;
        r.rank = static_cast<long>(rows.size()) + 1;
        r.clip_id = c.clip_id;
        r.start_frame = poses[0][c.poses[0]].start_frame;
        r.end_frame = poses[n - 1][c.poses[n - 1]].end_frame;
        for (std::size_t i = 0; i < n; ++i) {
            used[i][c.poses[i]] = true;
            r.frames.push_back(poses[i][c.poses[i]].best_frame);
        }
        r.score = c.total.score / static_cast<double>(n);
        r.matched_parts = c.total.parts;
        r.duration_s = static_cast<double>(r.end_frame - r.start_frame + 1) * c.frame_time;
        rows.push_back(std::move(r));
    }
    return rows;
}

}  // namespace posesketch
