// The matches of one level of a search (level_matches.h).
#include "query/level_matches.h"

#include <algorithm>
#include <limits>

namespace posesketch {

FullMatches full_matches(const CombinationIndex& drawn_parts, const CandidateKeys& candidates, long min_frames,
                         const DenseClipFilter& allowed) {
    std::vector<const Combination*> found;
    drawn_parts.matching(candidates.per_part(), found);
    FullMatches full;
    for (const Combination* c : found) {
        const long n = static_cast<long>(drawn_parts.runs_at_least(*c, min_frames));
        if (n == 0) continue;
        full.combinations.push_back({c, n});
        full.run_count += n;
        if (allowed.every_clip()) {
            full.allowed_count += n;
            continue;
        }
        for (auto r = drawn_parts.runs_begin(*c), e = r + n; r != e; ++r) full.allowed_count += allowed.allows(r->clip);
    }
    return full;
}

LevelMatches full_level(const CombinationIndex& drawn_parts, const FullMatches& full, PartMask drawn,
                        const DenseClipFilter& allowed) {
    LevelMatches level;
    level.runs.reserve(static_cast<std::size_t>(full.allowed_count));
    for (std::uint32_t group = 0; group < full.combinations.size(); ++group) {
        const MatchingCombination& m = full.combinations[group];
        for (auto r = drawn_parts.runs_begin(*m.combination), e = r + m.run_count; r != e; ++r)
            if (allowed.allows(r->clip)) level.runs.push_back({r->clip, r->start_frame, r->end_frame, group, 0});
        level.groups.frequency.push_back(m.run_count);
        level.groups.parts.push_back(drawn);
    }
    return level;
}

PartialLevels::PartialLevels(const SegmentIndex& index, const CandidateKeys& candidates, long min_frames,
                             const RunBounds* bounds, const DenseClipFilter& allowed)
    : index_(index), candidates_(candidates), min_frames_(min_frames), bounds_(bounds), allowed_(allowed) {}

LevelMatches PartialLevels::matches(int level) {
    const PartMask drawn = candidates_.drawn;
    LevelMatches out;
    for (PartMask subset = drawn; subset; subset = (subset - 1) & drawn) {
        if (part_count(subset) != level) continue;
        const CombinationIndex& combos = index_.combinations(subset);
        found_.clear();
        combos.matching(candidates_.per_part(), found_);
        RunBounds::ArcBones bones;
        if (bounds_) bones = bounds_->arc_bones(combos);
        for (const Combination* c : found_) {
            const std::size_t first = out.runs.size();
            const auto group = static_cast<std::uint32_t>(out.groups.frequency.size());
            const std::size_t usable = combos.runs_at_least(*c, min_frames_);
            if (bounds_) {
                run_bounds_.resize(usable + kRunBlock);
                bounds_->of_runs(combos, bones, *c, usable, run_bounds_.data());
            }
            for (std::size_t i = 0; i < usable; ++i)
                // A match lies inside its run, so the run's bound holds for it.
                split_run(combos.runs_begin(*c)[i], subset, group, bounds_ ? run_bounds_[i] : std::uint16_t(0),
                          out.runs);
            if (out.runs.size() == first) continue;
            out.groups.frequency.push_back(static_cast<long>(out.runs.size() - first));
            out.groups.parts.push_back(subset);
        }
    }
    // Frequencies count every clip; only allowed clips' matches compete.
    if (!allowed_.every_clip())
        out.runs.erase(std::remove_if(out.runs.begin(), out.runs.end(),
                                      [&](const CandidateRun& m) { return !allowed_.allows(m.clip); }),
                       out.runs.end());
    return out;
}

// The frames of a run of `subset` where no other drawn part has a candidate
// key, each stretch of at least min_frames one match. With bounds, each
// match's bound adds, for each part outside the subset, its drawn bones'
// bound from its segments (the run's bound counts only the subset's bones).
void PartialLevels::split_run(const CombinationRun& run, PartMask subset, std::uint32_t group,
                              std::uint16_t run_bound, std::vector<CandidateRun>& out) {
    const PartMask others = candidates_.drawn & ~subset;
    const PartMask outside_run = ~subset & kAllParts;
    covered_.clear();
    for (int q = 0; q < kPartCount; ++q) {
        if (!(others & (1u << q))) continue;
        const auto* first = index_.begin(static_cast<Part>(q), run.clip);
        const auto* last = index_.end(static_cast<Part>(q), run.clip);
        // A part's segments are disjoint and ordered, so their ends are ordered too.
        first = std::lower_bound(first, last, run.start_frame,
                                 [](const IndexedSegment& s, std::int32_t f) { return s.end_frame < f; });
        for (; first != last && first->start_frame <= run.end_frame; ++first)
            if (candidates_.allows(q, first->key))
                covered_.push_back({std::max(first->start_frame, run.start_frame),
                                    std::min(first->end_frame, run.end_frame)});
    }
    if (covered_.size() > 1) std::sort(covered_.begin(), covered_.end());
    std::int32_t from = run.start_frame;
    const auto emit = [&](std::int32_t lo, std::int32_t hi) {
        if (long(hi) - lo + 1 < min_frames_) return;
        unsigned bound = run_bound;
        // A filtered-out clip's match only counts toward the frequency: no bound needed.
        if (bounds_ && allowed_.allows(run.clip))
            for (int q = 0; q < kPartCount; ++q)
                if ((outside_run & (1u << q)) && bounds_->bounds_part(q)) bound += bounds_->of_segments(q, run.clip, lo, hi);
        out.push_back({run.clip, lo, hi, group, static_cast<std::uint16_t>(bound)});
    };
    for (const auto& [lo, hi] : covered_) {
        if (lo > from) emit(from, lo - 1);
        from = std::max(from, hi + 1);
    }
    if (from <= run.end_frame) emit(from, run.end_frame);
}

SelectedResult unscored_result(PartMask parts, std::uint32_t clip, std::int32_t start_frame, std::int32_t end_frame,
                               long frequency) {
    return {parts,     clip, start_frame, end_frame, frequency, std::numeric_limits<double>::quiet_NaN(),
            start_frame + (long(end_frame) - start_frame) / 2};
}

}  // namespace posesketch
