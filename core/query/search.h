// The search of METHOD §5, free of any storage: the drawing's candidate keys
// (query/candidates.h) are matched against the runs over which sets of parts
// keep their keys (index/combination_index.h), and the results ranked. The
// SQLite glue holds every segment of a database in a SegmentIndex
// (index/segment_index.h) and searches it; the form over a SegmentSource
// indexes only the candidate segments, for one search.
//
// Where each step lives: query/candidates.h (keys a drawing allows),
// query/level_matches.h (the runs of one level), query/paper_selection.h and
// query/shape_selection.h (the two rankings' top of a level),
// query/result_order.h (the order, written once), search.cpp (the levels in
// turn, the rows).
#pragma once

#include <vector>

#include "features/index_config.h"
#include "query/allowed_clips.h"
#include "query/search_options.h"
#include "query/sketch.h"

namespace posesketch {

class SegmentIndex;

// What a search returns, in this order:
//  1. Full matches: maximal runs of frames of one clip in which every drawn
//     (constrained) part has one of its candidate keys and no part changes its
//     key. They are the intersections arms ∩ legs ∩ torso of METHOD §5.
//  2. Only when there are fewer than `limit` of those, partial matches: the
//     frames where some but not all drawn parts match, cut by exactly which
//     parts match (each frame lands in one piece, so a frame never comes back
//     at two levels: a run where arms and legs match but not the torso is one
//     "arms+legs" result, not also an "arms" and a "legs" result). Pieces are
//     maximal runs of one set of matched parts with unchanged keys.
// Runs shorter than min_frames are dropped. `frequency` counts the results
// (after that filter, over the whole database) with the same matched parts
// and the same key for each of them. Order: query/result_order.h. Throws
// std::invalid_argument for bad options or a sketch that constrains nothing,
// InconsistentIndex (std::runtime_error) for an inconsistent index.
//
// Levels (numbers of matched parts) are enumerated from the top down and the
// search stops at the first level that fills `limit`: lower levels rank after
// every result of it. When a FrameSource is given, the paper ranking scores
// only the returned results; the shape ranking scores every result of the
// levels it enumerates that its run bounds do not rule out.
//
// Only clips `allowed` allows are searched: `limit` counts only them, and the
// results are those of the unfiltered search that come from them, in the same
// order (frequency still counts over the whole database).
//
// Seen from a view other than the front (or over a range of views), the
// candidate keys are the view's and the shape ranking scores every match
// from its frames' vectors (query/viewed_selection.h). mirror and distinct_s
// combine plain searches (query/search_passes.h).
//
// This form looks up every candidate key of every drawn part and indexes only
// those segments for this one search.
std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames, const AllowedClips& allowed = {});

// The same search over every segment of a database held in memory
// (index/segment_index.h), built once and reused by many searches: its cost
// follows the number of results at the levels it enumerates, not the
// database's size.
std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, const SegmentIndex& index,
                                 FrameSource* frames, SearchCounts* counts = nullptr,
                                 const AllowedClips& allowed = {});

}  // namespace posesketch
