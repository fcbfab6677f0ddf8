// The search of METHOD §5 (search.h): the levels of matched parts in turn,
// from all the drawn parts down, each selected by the ranking's selection
// into the answer's open slots, until they are filled; then the rows.
#include "query/search.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "index/combination_index.h"
#include "index/segment_index.h"
#include "query/candidates.h"
#include "query/closest_frame.h"
#include "query/level_matches.h"
#include "query/paper_selection.h"
#include "query/run_bounds.h"
#include "query/shape_score.h"
#include "query/shape_selection.h"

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

// The selected results as rows, numbered in order. The paper's ranking,
// given frames, scores only these.
std::vector<SearchResult> rows_of(const std::vector<SelectedResult>& selected, const CandidateKeys& candidates,
                                  const SearchOptions& options, const SegmentIndex& index,
                                  const DrawingCells& drawing, FrameSource* frames) {
    const std::string unconstrained = part_names(~candidates.drawn & kAllParts);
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
        r.frequency = s.frequency;
        r.score = s.score;
        r.best_frame = s.best_frame;
        if (options.rank == RankMode::paper && frames) {
            const ShapeFit fit = closest_frame(drawing, index, *frames, r.clip_id, r.start_frame, r.end_frame, buffer);
            r.score = fit.score;
            r.best_frame = fit.best_frame;
        }
    }
    return rows;
}

std::vector<SearchResult> search_index(const Sketch& sketch, const SearchOptions& options,
                                       const CandidateKeys& candidates, const SegmentIndex& index,
                                       FrameSource* frames, SearchCounts& counts) {
    const bool by_shape = options.rank == RankMode::shape;
    const DrawingCells drawing(sketch);
    const RunBounds bounds(drawing, index);
    std::vector<SelectedResult> selected;
    const auto limit = static_cast<std::size_t>(options.limit);  // check_options: at least 1
    const auto open_slots = [&] { return limit > selected.size() ? limit - selected.size() : 0; };

    const PartMask drawn = candidates.drawn;
    const CombinationIndex& drawn_parts = index.combinations(drawn);
    const FullMatches full = full_matches(drawn_parts, candidates, options.min_frames);
    counts.full_matches = full.run_count;
    counts.lowest_level = part_count(drawn);
    if (by_shape)
        counts.shape_scored +=
            select_closest_full_matches({bounds, index, *frames}, drawn_parts, full, drawn, open_slots(), selected);
    else
        select_paper_full_matches(drawn_parts, full, drawn, open_slots(), selected);

    // Lower levels rank after every result of a higher one: enumerated only
    // while the levels above leave slots open.
    PartialLevels partial(index, candidates, options.min_frames, by_shape ? &bounds : nullptr);
    long seen = full.run_count;
    for (int level = part_count(drawn) - 1; level >= 1 && seen < options.limit; --level) {
        LevelMatches matches = partial.matches(level);
        const long n = static_cast<long>(matches.runs.size());
        if (by_shape)
            counts.shape_scored += select_closest_of_level({bounds, index, *frames}, matches, open_slots(), selected);
        else
            select_paper_level(matches, open_slots(), selected);
        counts.partial_matches += n;
        counts.lowest_level = level;
        seen += n;
    }
    return rows_of(selected, candidates, options, index, drawing, frames);
}

}  // namespace

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, const SegmentIndex& index,
                                 FrameSource* frames, SearchCounts* counts) {
    check_options(options);
    check_frames(options, frames);
    const CandidateKeys candidates = candidate_keys_of(sketch, config, options.tolerance_deg);
    SearchCounts seen;
    auto results = search_index(sketch, options, candidates, index, frames, seen);
    if (counts) *counts = seen;
    return results;
}

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames) {
    check_options(options);
    check_frames(options, frames);
    const CandidateKeys candidates = candidate_keys_of(sketch, config, options.tolerance_deg);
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
    return search_index(sketch, options, candidates, index, frames, seen);
}

}  // namespace posesketch
