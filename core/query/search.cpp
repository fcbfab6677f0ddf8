// The search of METHOD §5 (search.h): the levels of matched parts in turn,
// from all the drawn parts down, each selected by the ranking's selection
// into the answer's open slots, until they are filled; then the rows.
#include "query/search.h"

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "index/combination_index.h"
#include "index/segment_index.h"
#include "query/allowed_clips.h"
#include "query/candidates.h"
#include "query/closest_frame.h"
#include "query/level_matches.h"
#include "query/paper_selection.h"
#include "query/run_bounds.h"
#include "query/shape_score.h"
#include "query/search_passes.h"
#include "query/shape_selection.h"
#include "query/view_score.h"
#include "query/viewed_selection.h"

namespace posesketch {
namespace {

void check_options(const SearchOptions& options) {
    if (options.limit < 1 || options.limit > 100000)
        throw std::invalid_argument("search option 'limit' must lie in [1, 100000], got " +
                                    std::to_string(options.limit));
    if (options.min_frames < 1)
        throw std::invalid_argument("search option 'min_frames' must be at least 1, got " +
                                    std::to_string(options.min_frames));
    if (!(options.tolerance_deg >= 0.0 && options.tolerance_deg <= 45.0))
        throw std::invalid_argument("search option 'tolerance_deg' must lie in [0, 45], got " +
                                    std::to_string(options.tolerance_deg));
    if (!(options.distinct_s >= 0.0) || (options.distinct_s > 0.0 && options.rank != RankMode::shape))
        throw std::invalid_argument("search option 'distinct_s' must be 0, or positive with the shape ranking");
    if (!(options.length_weight_deg >= 0.0) || (options.length_weight_deg > 0.0 && options.rank != RankMode::shape))
        throw std::invalid_argument("search option 'length_weight_deg' must be 0, or positive with the shape ranking");
}

void check_frames(const SearchOptions& options, const FrameSource* frames) {
    if (options.rank == RankMode::shape && !frames)
        throw std::invalid_argument(
            "rank \"shape\" needs the frames' bone vectors, and none are available");
}

std::string part_names(PartMask mask) {
    std::string names;
    for (int p = 0; p < kPartCount; ++p) {
        if (!(mask & (1u << p))) continue;
        if (!names.empty()) names += ",";
        names += part_name(static_cast<Part>(p));
    }
    return names;
}

PartMask incomplete_parts(const Sketch& sketch) {
    PartMask mask = 0;
    for (int p = 0; p < kPartCount; ++p)
        if (sketch.incomplete(static_cast<Part>(p))) mask |= 1u << p;
    return mask;
}

// The view a drawing is seen from, when it is not the front.
std::optional<ViewedDrawing> viewed_of(const Sketch& sketch, const SearchOptions& options) {
    if (options.frontal()) return std::nullopt;
    return ViewedDrawing(sketch, options.view_deg, options.view_tolerance_deg);
}

// The selected results as rows, numbered in order. The paper's ranking,
// given frames, scores only these (from the view, when not the front).
std::vector<SearchResult> rows_of(const std::vector<SelectedResult>& selected, const Sketch& sketch,
                                  const CandidateKeys& candidates, const SearchOptions& options,
                                  const SegmentIndex& index, const DrawingCells& drawing,
                                  const std::optional<ViewedDrawing>& viewed, FrameSource* frames) {
    const std::string unconstrained = part_names(~candidates.drawn & kAllParts);
    const std::string incomplete = part_names(incomplete_parts(sketch));
    std::vector<SearchResult> rows(selected.size());
    std::vector<BoneFrame> buffer;
    for (std::size_t i = 0; i < selected.size(); ++i) {
        const SelectedResult& s = selected[i];
        SearchResult& r = rows[i];
        r.rank = static_cast<long>(i) + 1;
        r.clip_id = index.clip_id(s.clip);
        r.start_frame = s.start_frame;
        r.end_frame = s.end_frame;
        r.matched_parts = part_count(s.parts);
        r.parts = part_names(s.parts);
        r.unconstrained = unconstrained;
        r.incomplete = incomplete;
        r.frequency = s.frequency;
        r.score = s.score;
        r.best_frame = s.best_frame;
        if (options.rank == RankMode::paper && frames && viewed) {
            const ViewedFit fit =
                closest_viewed_frame(*viewed, *frames, r.clip_id, r.start_frame, r.end_frame, true, buffer);
            r.score = fit.score;
            r.best_frame = fit.best_frame;
        } else if (options.rank == RankMode::paper && frames) {
            const ShapeFit fit = closest_frame(drawing, index, *frames, r.clip_id, r.start_frame, r.end_frame, buffer);
            r.score = fit.score;
            r.best_frame = fit.best_frame;
        }
    }
    return rows;
}

// One plain search of one drawing: `limit` rows of the allowed clips.
std::vector<SearchResult> search_index(const Sketch& sketch, const SearchOptions& options,
                                       const CandidateKeys& candidates, const SegmentIndex& index,
                                       FrameSource* frames, const DenseClipFilter& allowed, SearchCounts& counts) {
    const bool by_shape = options.rank == RankMode::shape;
    // Seen from another view the shape ranking scores every match from its
    // frames: the run bounds are frontal.
    const std::optional<ViewedDrawing> viewed = viewed_of(sketch, options);
    const bool by_view = by_shape && viewed;
    const DrawingCells drawing(sketch);
    const RunBounds bounds(drawing, index);
    std::vector<SelectedResult> selected;
    const auto limit = static_cast<std::size_t>(options.limit);  // check_options: at least 1
    const auto open_slots = [&] { return limit > selected.size() ? limit - selected.size() : 0; };

    const PartMask drawn = candidates.drawn;
    const CombinationIndex& drawn_parts = index.combinations(drawn);
    const FullMatches full = full_matches(drawn_parts, candidates, options.min_frames, allowed);
    counts.full_matches = full.run_count;
    counts.lowest_level = part_count(drawn);
    if (by_view)
        counts.shape_scored +=
            select_viewed(*viewed, index, *frames, full_level(drawn_parts, full, drawn, allowed), open_slots(), selected);
    else if (by_shape)
        counts.shape_scored += select_closest_full_matches({bounds, index, *frames}, drawn_parts, full, drawn, allowed,
                                                           open_slots(), selected);
    else
        select_paper_full_matches(drawn_parts, full, drawn, allowed, open_slots(), selected);

    // Lower levels rank after every result of a higher one: enumerated only
    // while the levels above leave slots open (counting allowed clips only).
    PartialLevels partial(index, candidates, options.min_frames, by_shape && !by_view ? &bounds : nullptr, allowed);
    long seen = full.allowed_count;
    for (int level = part_count(drawn) - 1; level >= 1 && seen < options.limit; --level) {
        LevelMatches matches = partial.matches(level);
        const long n = static_cast<long>(matches.runs.size());
        if (by_view)
            counts.shape_scored += select_viewed(*viewed, index, *frames, matches, open_slots(), selected);
        else if (by_shape)
            counts.shape_scored += select_closest_of_level({bounds, index, *frames}, matches, open_slots(), selected);
        else
            select_paper_level(matches, open_slots(), selected);
        counts.partial_matches += n;
        counts.lowest_level = level;
        seen += n;
    }
    return rows_of(selected, sketch, candidates, options, index, drawing, viewed, frames);
}

// The candidate keys of a drawing, from the options' view.
CandidateKeys candidates_of(const Sketch& sketch, const IndexConfig& config, const SearchOptions& options) {
    return candidate_keys_of(sketch, config, options.tolerance_deg, {options.view_deg, options.view_tolerance_deg});
}

// The passes one search needs (search_passes.h), or the one plain pass.
std::vector<SearchResult> run_passes(const Sketch& sketch, const SearchOptions& options, FrameSource* frames,
                                     const SearchPass& pass) {
    if (!needs_passes(options)) return pass(sketch, options.limit);
    return combined_passes(sketch, options, frames, pass);
}

}  // namespace

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, const SegmentIndex& index,
                                 FrameSource* frames, SearchCounts* counts, const AllowedClips& allowed) {
    check_options(options);
    check_frames(options, frames);
    const DenseClipFilter filter(allowed, index);
    SearchCounts seen;
    const SearchPass pass = [&](const Sketch& drawing, long depth) {
        SearchOptions one = options;
        one.limit = depth;
        return search_index(drawing, one, candidates_of(drawing, config, one), index, frames, filter, seen);
    };
    auto results = run_passes(sketch, options, frames, pass);
    if (counts) *counts = seen;
    return results;
}

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames, const AllowedClips& allowed) {
    check_options(options);
    check_frames(options, frames);
    const SearchPass pass = [&](const Sketch& drawing, long depth) {
        SearchOptions one = options;
        one.limit = depth;
        const CandidateKeys candidates = candidates_of(drawing, config, one);
        // Only candidate segments can take part in a match or cover a frame.
        SegmentIndex index;
        std::vector<ClipInterval> found;
        for (int p = 0; p < kPartCount; ++p) {
            for (PartKey key : candidates.keys[p]) {
                found.clear();
                segments.lookup(static_cast<Part>(p), key, found);
                for (const ClipInterval& s : found)
                    index.add(static_cast<Part>(p), s.key, s.clip_id, s.start_frame, s.end_frame,
                              s.directions.empty() ? nullptr : s.directions.data());
            }
        }
        index.finish();
        SearchCounts seen;
        return search_index(drawing, one, candidates, index, frames, DenseClipFilter(allowed, index), seen);
    };
    return run_passes(sketch, options, frames, pass);
}

}  // namespace posesketch
