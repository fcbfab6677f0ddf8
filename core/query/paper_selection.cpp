// The paper's ranking's top of a level (paper_selection.h).
#include "query/paper_selection.h"

#include <algorithm>

#include "index/run_order.h"

namespace posesketch {

void select_paper_full_matches(const CombinationIndex& drawn_parts, const FullMatches& full, PartMask drawn,
                               const DenseClipFilter& allowed, std::size_t slots, std::vector<SelectedResult>& out) {
    // A heap hands out the tiers of equal frequency from the top without
    // sorting the rest.
    std::vector<MatchingCombination> heap = full.combinations;
    const auto lower = [](const MatchingCombination& a, const MatchingCombination& b) {
        return a.run_count < b.run_count;
    };
    std::make_heap(heap.begin(), heap.end(), lower);
    auto heap_end = heap.end();
    std::vector<SelectedResult> tier;
    while (heap_end != heap.begin() && slots > 0) {
        const long frequency = heap.front().run_count;
        const std::size_t per_combination = std::min<std::size_t>(slots, static_cast<std::size_t>(frequency));
        tier.clear();
        while (heap_end != heap.begin() && heap.front().run_count == frequency) {
            const Combination& c = *heap.front().combination;
            std::size_t taken = 0;
            for (auto r = drawn_parts.runs_begin(c), e = r + frequency; r != e && taken < per_combination; ++r) {
                if (!allowed.allows(r->clip)) continue;
                tier.push_back(unscored_result(drawn, r->clip, r->start_frame, r->end_frame, frequency));
                ++taken;
            }
            std::pop_heap(heap.begin(), heap_end, lower);
            --heap_end;
        }
        // One frequency throughout: longer, then earlier.
        const std::size_t keep = std::min(slots, tier.size());
        std::partial_sort(tier.begin(), tier.begin() + keep, tier.end(),
                          [](const SelectedResult& a, const SelectedResult& b) {
                              return paper_before(a.frequency, {a.clip, a.start_frame, long(a.end_frame) - a.start_frame + 1},
                                                  b.frequency, {b.clip, b.start_frame, long(b.end_frame) - b.start_frame + 1});
                          });
        out.insert(out.end(), tier.begin(), tier.begin() + keep);
        slots -= keep;
    }
}

void select_paper_level(LevelMatches& level, std::size_t slots, std::vector<SelectedResult>& out) {
    const std::vector<long>& frequency = level.groups.frequency;
    const auto before = [&](const CandidateRun& a, const CandidateRun& b) {
        return paper_before(frequency[a.group], {a.clip, a.start_frame, long(a.end_frame) - a.start_frame + 1},
                            frequency[b.group], {b.clip, b.start_frame, long(b.end_frame) - b.start_frame + 1});
    };
    std::vector<CandidateRun>& runs = level.runs;
    const std::size_t keep = std::min(slots, runs.size());
    std::partial_sort(runs.begin(), runs.begin() + keep, runs.end(), before);
    for (std::size_t i = 0; i < keep; ++i) {
        const CandidateRun& run = runs[i];
        out.push_back(unscored_result(level.groups.parts[run.group], run.clip, run.start_frame, run.end_frame,
                                      frequency[run.group]));
    }
}

}  // namespace posesketch
