// The shape ranking's top of a level seen from another view (viewed_selection.h).
#include "query/viewed_selection.h"

#include <algorithm>
#include <limits>
#include <string>

#include "index/inconsistent_index.h"
#include "index/run_order.h"

namespace posesketch {

ViewedFit closest_viewed_frame(const ViewedDrawing& viewed, FrameSource& frames, std::int64_t clip_id,
                               long start_frame, long end_frame, bool fine, std::vector<BoneFrame>& buffer) {
    buffer.clear();
    frames.frames(clip_id, start_frame, end_frame, buffer);
    if (static_cast<long>(buffer.size()) != end_frame - start_frame + 1)
        throw InconsistentIndex("frame vectors of clip " + std::to_string(clip_id) + " frames " +
                                std::to_string(start_frame) + ".." + std::to_string(end_frame) + " are missing");
    const UpAxis up = frames.up_axis(clip_id);
    ViewedFit best{std::numeric_limits<double>::infinity(), start_frame};
    for (std::size_t f = 0; f < buffer.size(); ++f) {
        const double s = (fine ? viewed.fit(buffer[f], up) : viewed.coarse_fit(buffer[f], up)).score;
        if (s < best.score) best = {s, start_frame + static_cast<long>(f)};
    }
    return best;
}

long select_viewed(const ViewedDrawing& viewed, const SegmentIndex& index, FrameSource& frames,
                   const LevelMatches& level, std::size_t slots, std::vector<SelectedResult>& out) {
    const std::size_t n = level.runs.size();
    if (slots == 0 || n == 0) return 0;
    std::vector<double> score(n, std::numeric_limits<double>::infinity());
    std::vector<long> best(n, 0);
    std::vector<BoneFrame> buffer;
    long scored = 0;
    const auto score_match = [&](std::size_t i, bool fine) {
        const CandidateRun& m = level.runs[i];
        const ViewedFit fit =
            closest_viewed_frame(viewed, frames, index.clip_id(m.clip), m.start_frame, m.end_frame, fine, buffer);
        score[i] = fit.score;
        best[i] = fit.best_frame;
        ++scored;
    };
    const auto place = [&](std::size_t i) {
        const CandidateRun& m = level.runs[i];
        return RunPlace{m.clip, m.start_frame, long(m.end_frame) - m.start_frame + 1};
    };
    const auto closer = [&](std::size_t a, std::size_t b) { return shape_before(score[a], place(a), score[b], place(b)); };

    const bool sift = viewed.has_range();
    for (std::size_t i = 0; i < n; ++i) score_match(i, !sift);
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    if (sift) {
        const std::size_t refine = std::min(n, 4 * slots + 40);
        std::partial_sort(order.begin(), order.begin() + static_cast<long>(refine), order.end(), closer);
        for (std::size_t i = 0; i < refine; ++i) score_match(order[i], true);
    }
    const std::size_t keep = std::min(slots, n);
    std::partial_sort(order.begin(), order.begin() + static_cast<long>(keep), order.end(), closer);
    for (std::size_t i = 0; i < keep; ++i) {
        const CandidateRun& m = level.runs[order[i]];
        SelectedResult r = unscored_result(level.groups.parts[m.group], m.clip, m.start_frame, m.end_frame,
                                           level.groups.frequency[m.group]);
        r.score = score[order[i]];
        r.best_frame = best[order[i]];
        out.push_back(r);
    }
    return scored;
}

}  // namespace posesketch
