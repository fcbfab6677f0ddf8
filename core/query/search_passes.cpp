// A search's mirror and its one result per moment (search_passes.h).
#include "query/search_passes.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <string>
#include <unordered_map>

#include "index/inconsistent_index.h"
#include "query/length_fit.h"
#include "query/result_order.h"
#include "query/view_score.h"

namespace posesketch {

bool needs_passes(const SearchOptions& options) {
    return options.mirror || options.distinct_s > 0.0 || options.length_weight_deg > 0.0;
}

std::vector<SearchResult> combined_passes(const Sketch& sketch, const SearchOptions& options, FrameSource* frames,
                                          const SearchPass& pass) {
    constexpr long kMaxDepth = 100000;
    const long limit = options.limit;
    const bool distinct = options.distinct_s > 0.0 && frames;
    const bool lengths = options.length_weight_deg > 0.0 && frames;
    // Repeats are common (a held pose cut by key changes), and lengths may
    // lift a result from further down: start well past the limit.
    long depth = distinct || lengths ? std::min(kMaxDepth, std::max(limit * 4, limit + 40)) : limit;
    // The mirror constrains the parts the drawing does, left and right swapped.
    std::optional<Sketch> mirror;
    if (options.mirror) mirror = mirror_sketch(sketch);
    std::unordered_map<std::int64_t, long> window;  // per clip, frames within distinct_s
    const auto window_of = [&](std::int64_t clip) {
        auto it = window.find(clip);
        if (it == window.end())
            it = window.emplace(clip, std::lround(options.distinct_s / frames->frame_time(clip))).first;
        return it->second;
    };
    // Adds the length term of a result's best frame to its score. Over a
    // range of views the lengths are seen from the view the frame fits best:
    // the drawing's and its mirror's views, made once.
    std::optional<ViewedDrawing> viewed, viewed_mirror;
    if (lengths && options.view_tolerance_deg > 0.0) {
        viewed.emplace(sketch, options.view_deg, options.view_tolerance_deg);
        if (mirror) viewed_mirror.emplace(*mirror, options.view_deg, options.view_tolerance_deg);
    }
    std::vector<BoneFrame> frame;
    const auto weigh_lengths = [&](SearchResult& r) {
        frame.clear();
        frames->frames(r.clip_id, r.best_frame, r.best_frame, frame);
        if (frame.size() != 1)
            throw InconsistentIndex("frame vectors of clip " + std::to_string(r.clip_id) + " lack frame " +
                                    std::to_string(r.best_frame));
        const Sketch& drawing = r.mirrored ? *mirror : sketch;
        const UpAxis up = frames->up_axis(r.clip_id);
        const std::optional<ViewedDrawing>& range = r.mirrored ? viewed_mirror : viewed;
        const double view = range ? range->fit(frame.front(), up).view_deg : options.view_deg;
        r.score += options.length_weight_deg * length_mismatch(drawing, frame.front(), up, view);
    };
    for (;;) {
        std::vector<SearchResult> merged = pass(sketch, depth);
        bool complete = static_cast<long>(merged.size()) < depth;
        if (mirror) {
            std::vector<SearchResult> other = pass(*mirror, depth);
            complete = complete && static_cast<long>(other.size()) < depth;
            for (auto& r : other) r.mirrored = true;
            std::vector<SearchResult> both;
            both.reserve(merged.size() + other.size());
            // Each list is in rank order; the drawing's own result first on a tie.
            std::merge(merged.begin(), merged.end(), other.begin(), other.end(), std::back_inserter(both),
                       [&](const SearchResult& a, const SearchResult& b) { return ranks_before(a, b, options.rank); });
            // The first `depth` of the merge are exact; when both lists are whole, all of it is.
            if (!complete && static_cast<long>(both.size()) > depth) both.resize(static_cast<std::size_t>(depth));
            merged.swap(both);
        }
        // Lengths are read from each result's best frame: only the head of
        // the list, `limit` + 40 deep, is ranked again by them before repeats
        // are passed over; results taken from below it are weighed then.
        const std::size_t head = lengths ? std::min(merged.size(), static_cast<std::size_t>(limit) + 40) : 0;
        for (std::size_t i = 0; i < head; ++i) weigh_lengths(merged[i]);
        std::stable_sort(merged.begin(), merged.begin() + static_cast<long>(head),
                         [&](const SearchResult& a, const SearchResult& b) { return ranks_before(a, b, RankMode::shape); });
        std::vector<SearchResult> out;
        std::unordered_map<std::int64_t, std::vector<long>> kept;  // per clip, its kept results' best frames
        for (std::size_t i = 0; i < merged.size(); ++i) {
            SearchResult& r = merged[i];
            if (static_cast<long>(out.size()) == limit) break;
            if (distinct) {
                const long w = window_of(r.clip_id);
                std::vector<long>& near = kept[r.clip_id];
                if (std::any_of(near.begin(), near.end(), [&](long f) { return std::labs(f - r.best_frame) < w; }))
                    continue;
                near.push_back(r.best_frame);
            }
            if (lengths && i >= head) weigh_lengths(r);
            out.push_back(std::move(r));
        }
        if (static_cast<long>(out.size()) >= limit || complete || depth >= kMaxDepth) {
            // Rows from below the head, weighed now, take their place by score; no two rows lie
            // within distinct_s of each other, so any order keeps one result per moment.
            if (lengths && out.size() > 1)
                std::stable_sort(out.begin(), out.end(), [&](const SearchResult& a, const SearchResult& b) {
                    return ranks_before(a, b, RankMode::shape);
                });
            for (std::size_t i = 0; i < out.size(); ++i) out[i].rank = static_cast<long>(i) + 1;
            return out;
        }
        depth = std::min(kMaxDepth, depth * 4);
    }
}

}  // namespace posesketch
