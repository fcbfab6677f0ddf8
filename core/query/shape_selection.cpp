// The shape ranking's top of a level (shape_selection.h).
#include "query/shape_selection.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "index/run_order.h"
#include "query/closest_frame.h"

namespace posesketch {
namespace {

RunPlace place_of(const CandidateRun& m) { return {m.clip, m.start_frame, long(m.end_frame) - m.start_frame + 1}; }

// The `keep` closest of the matches offered to it, each scored only while
// its bound can still reach the last kept.
class ClosestMatches {
public:
    ClosestMatches(const ShapeInputs& in, std::size_t keep) : in_(in), drawing_(in.bounds.drawing()), keep_(keep) {}

    // matches: in increasing order of bound.
    void offer(const std::vector<CandidateRun>& matches) {
        if (keep_ == 0) return;
        for (const CandidateRun& m : matches) {
            // A bound equal to the last kept's score may still win its tie on clip order.
            if (full() && drawing_.run_bound(m.bound) > kept_.front().units) return;
            score(m);
        }
    }

    // The highest run bound, in arc cells, that can still reach the last kept.
    unsigned highest_useful_bound() const {
        if (!full()) return ~0u;
        // Every score includes the run bound of no arc distance.
        const ScoreUnits above = kept_.front().units - drawing_.run_bound(0);
        return static_cast<unsigned>(std::min<ScoreUnits>(above >> kUnitsPerArcCellShift, ~0u));
    }

    // Appends the kept matches as results, in rank order.
    void append_in_rank_order(const MatchTable& groups, std::vector<SelectedResult>& out) {
        std::sort(kept_.begin(), kept_.end(), closer);
        for (const ScoredMatch& k : kept_) {
            SelectedResult r = unscored_result(groups.parts[k.match.group], k.match.clip, k.match.start_frame,
                                               k.match.end_frame, groups.frequency[k.match.group]);
            r.score = drawing_.degrees(k.units);
            r.best_frame = k.best_frame;
            out.push_back(r);
        }
        kept_.clear();
    }

    long scored() const { return scored_; }

private:
    struct ScoredMatch {
        ScoreUnits units;  // its score, exact
        CandidateRun match;
        long best_frame;
    };
    static bool closer(const ScoredMatch& a, const ScoredMatch& b) {
        return shape_before(a.units, place_of(a.match), b.units, place_of(b.match));
    }
    bool full() const { return kept_.size() == keep_; }

    void score(const CandidateRun& m) {
        ++scored_;
        const ScoreUnits at_most = full() ? kept_.front().units : kAnyScore;
        const std::optional<ShapeFit> fit = closest_indexed_frame(drawing_, in_.index, in_.frames, m.clip, m.start_frame,
                                                                  m.end_frame, buffer_, at_most);
        if (!fit) return;
        const ScoredMatch k{fit->units, m, fit->best_frame};
        if (!full()) {
            kept_.push_back(k);
            std::push_heap(kept_.begin(), kept_.end(), closer);
        } else if (closer(k, kept_.front())) {
            std::pop_heap(kept_.begin(), kept_.end(), closer);
            kept_.back() = k;
            std::push_heap(kept_.begin(), kept_.end(), closer);
        }
    }

    const ShapeInputs& in_;
    const DrawingCells& drawing_;
    std::size_t keep_;
    std::vector<ScoredMatch> kept_;  // a heap, the farthest kept on top
    std::vector<BoneFrame> buffer_;  // frames read for a clip without cells
    long scored_ = 0;
};

// Matches in increasing order of bound, the order among equal bounds kept:
// by counting, as bounds are small numbers.
void sort_by_bound(std::vector<CandidateRun>& matches) {
    std::vector<std::size_t> next;
    for (const CandidateRun& m : matches) {
        if (m.bound + 1u >= next.size()) next.resize(m.bound + 2u, 0);
        ++next[m.bound + 1u];
    }
    for (std::size_t b = 1; b < next.size(); ++b) next[b] += next[b - 1];
    std::vector<CandidateRun> sorted(matches.size());
    for (const CandidateRun& m : matches) sorted[next[m.bound]++] = m;
    matches.swap(sorted);
}

}  // namespace

long select_closest_full_matches(const ShapeInputs& in, const CombinationIndex& drawn_parts, const FullMatches& full,
                                 PartMask drawn, const DenseClipFilter& allowed, std::size_t slots,
                                 std::vector<SelectedResult>& out) {
    const std::size_t keep = std::min<std::size_t>(slots, static_cast<std::size_t>(full.allowed_count));
    if (keep == 0) return 0;
    const auto& combinations = full.combinations;
    std::vector<std::uint16_t> bounds(static_cast<std::size_t>(full.run_count) + kRunBlock);
    const RunBounds::ArcBones bones = in.bounds.arc_bones(drawn_parts);
    MatchTable groups;
    std::vector<std::uint32_t> runs_per_bound(255u * static_cast<unsigned>(bones.count) + 1, 0);
    std::size_t at = 0;
    for (const MatchingCombination& m : combinations) {
        const auto n = static_cast<std::size_t>(m.run_count);
        // Blocks past this combination's runs are overwritten by the next one's.
        // Bounds come in blocks of runs: every run gets one, only the allowed are counted.
        in.bounds.of_runs(drawn_parts, bones, *m.combination, n, bounds.data() + at);
        const CombinationRun* run = drawn_parts.runs_begin(*m.combination);
        for (std::size_t r = at; r < at + n; ++r, ++run)
            if (allowed.allows(run->clip)) ++runs_per_bound[bounds[r]];
        at += n;
        groups.frequency.push_back(m.run_count);
        groups.parts.push_back(drawn);
    }
    while (runs_per_bound.size() > 1 && runs_per_bound.back() == 0) runs_per_bound.pop_back();
    // The first round: up to the keep-th lowest bound, and 3° further.
    const unsigned most = static_cast<unsigned>(runs_per_bound.size()) - 1;
    std::size_t seen = 0;
    unsigned high = 0;
    while (seen + runs_per_bound[high] < keep) seen += runs_per_bound[high++];
    const double arc_cell_deg = in.bounds.drawing().degrees(ScoreUnits(1) << kUnitsPerArcCellShift);
    high = std::min(most, high + static_cast<unsigned>(std::ceil(3.0 / arc_cell_deg)));
    ClosestMatches closest(in, keep);
    std::vector<CandidateRun> round;
    std::vector<std::size_t> next;  // per bound of the round, where its next match goes
    for (unsigned low = 0;;) {
        // In order of bound without sorting: each bound's runs go to their own stretch.
        next.assign(high - low + 2, 0);
        for (unsigned b = low; b <= high; ++b) next[b - low + 1] = next[b - low] + runs_per_bound[b];
        round.resize(next.back());
        std::size_t i = 0;
        for (std::uint32_t group = 0; group < combinations.size(); ++group) {
            const CombinationRun* r = drawn_parts.runs_begin(*combinations[group].combination);
            for (const CombinationRun* e = r + combinations[group].run_count; r != e; ++r, ++i)
                if (bounds[i] >= low && bounds[i] <= high && allowed.allows(r->clip))
                    round[next[bounds[i] - low]++] = {r->clip, r->start_frame, r->end_frame, group, bounds[i]};
        }
        closest.offer(round);
        const unsigned useful = closest.highest_useful_bound();
        if (high >= most || useful <= high) break;
        low = high + 1;
        high = std::min(useful, most);
    }
    closest.append_in_rank_order(groups, out);
    return closest.scored();
}

long select_closest_of_level(const ShapeInputs& in, LevelMatches& level, std::size_t slots,
                             std::vector<SelectedResult>& out) {
    sort_by_bound(level.runs);
    ClosestMatches closest(in, std::min(slots, level.runs.size()));
    closest.offer(level.runs);
    closest.append_in_rank_order(level.groups, out);
    return closest.scored();
}

}  // namespace posesketch
