// The search of METHOD §5, free of any storage: the drawing's candidate keys
// are matched against the runs over which sets of parts keep their keys
// (combination_index.h), and the results ranked. The SQLite glue holds every
// segment of a database in a SegmentIndex (segment_index.h) and searches it;
// the form over a SegmentSource indexes only the candidate segments, for one
// search.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "allowed_clips.h"
#include "body_frame.h"
#include "index_config.h"
#include "part_keys.h"
#include "segment_index.h"
#include "sketch.h"

namespace posesketch {

struct ClipInterval {
    std::int64_t clip_id;
    long start_frame;
    long end_frame;  // inclusive
    PartKey key;     // the key of the segment this came from
    // and its direction cells (Segment::directions); may be empty
    std::vector<std::uint16_t> directions;
};

class SegmentSource {
public:
    virtual ~SegmentSource() = default;
    // Appends every stored segment of (part, key), ordered by clip, then start.
    virtual void lookup(Part part, PartKey key, std::vector<ClipInterval>& out) = 0;
};

// Per-frame data for ranking by the drawing's shape, read only for clips the
// index holds no direction cells of (SegmentIndex::has_directions); optional.
class FrameSource {
public:
    virtual ~FrameSource() = default;
    // Bone vectors and root vector of frames [start, end] of a clip, in order.
    virtual void frames(std::int64_t clip_id, long start_frame, long end_frame,
                        std::vector<BoneFrame>& out) = 0;
    // Both asked once per result or scored run: keep them cheap (cache per clip).
    virtual double frame_time(std::int64_t clip_id) = 0;
    virtual UpAxis up_axis(std::int64_t clip_id) = 0;
};

enum class RankMode { paper, shape };
const char* rank_mode_name(RankMode m);

// A struct's defaults are the paper's ranking, which needs no frames; what
// sketch_search uses without options is default_search_options().
struct SearchOptions {
    long limit = 100;
    long min_frames = 1;
    double tolerance_deg = 10.0;
    RankMode rank = RankMode::paper;
    bool canvas_coordinates = false;
    // A result whose best frame lies within this many seconds of a
    // higher-ranked result's best frame in the same clip is passed over (one
    // result per moment); 0 keeps every result. Shape ranking only.
    double distinct_s = 0.0;
    // Search the drawing's left-right mirror too (mirror_sketch), ranked together.
    bool mirror = false;
    // Where the drawing is seen from (METHOD §7), and every view within
    // view_tolerance_deg of it.
    double view_deg = 0.0;
    double view_tolerance_deg = 0.0;

    bool frontal() const { return view_deg == 0.0 && view_tolerance_deg == 0.0; }
};

// The default ranking is the shape ranking: it finds drawn frames several
// times as often as the paper's (bench/quality: hit@10 64.8% against 11.8% at
// 10° of drawing jitter). It scores from the direction cells held in memory,
// and its run bounds (shape_score.h) leave it about `limit` runs to score:
// about half a millisecond at 1M frames (bench/search).
// {"rank": "paper"} asks for the paper's. Without tolerance_deg the tolerance follows the rank: 10° for the
// paper's (it only gets worse wider), 20° for the shape ranking (drawings with
// more jitter keep their key, at 1.7 points of hit@10 on the least jittered
// ones).
double default_tolerance_deg(RankMode rank);
SearchOptions default_search_options();

// The default ranking also passes over repeats of one moment: distinct_s
// 0.25, the quality benchmark's "shape distinct" rule (docs/quality-bench.md:
// at or above the shape ranking on every level). The paper ranking keeps
// every result (METHOD §5).
double default_distinct_s(RankMode rank);

// Parses {"limit": 20, "min_frames": 3, "tolerance_deg": 5, "rank": "paper",
// "y_down": true, "distinct_s": 0, "mirror": true, "view_deg": 90,
// "view_tolerance_deg": 30} onto default_search_options(); without
// tolerance_deg (distinct_s) it is the rank's default. Throws
// std::invalid_argument on unknown options or values of the wrong type or
// range.
SearchOptions parse_search_options(const std::string& json_text);

struct SearchResult {
    long rank = 0;  // 1-based
    std::int64_t clip_id = 0;
    long start_frame = 0;
    long end_frame = 0;
    int matched_parts = 0;
    std::string parts;   // matched part names, comma-separated, in Part order
    std::string unconstrained;  // parts the sketch did not draw
    std::string incomplete;     // parts drawn in part, which constrained nothing (Sketch::incomplete)
    bool mirrored = false;      // found through the drawing's mirror (SearchOptions::mirror)
    long frequency = 0;  // results sharing this matched key combination
    // Shape score of best_frame: mean angle in degrees between the drawn
    // bones and the frame's projected ones, as its direction cells keep them
    // (shape_score.h), lower is closer; NaN when no FrameSource was given.
    double score = 0.0;
    long best_frame = 0;  // closest frame to the drawing; the middle one without a FrameSource
};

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
// and the same key for each of them. Ranking: ranking.h. Throws
// std::invalid_argument for bad options or a sketch that constrains nothing,
// std::runtime_error for an inconsistent index.
//
// Levels (numbers of matched parts) are enumerated from the top down and the
// search stops at the first level that fills `limit`: lower levels rank after
// every result of it. When a FrameSource is given, the paper ranking scores
// only the returned results; the shape ranking scores every result of the
// levels it enumerates.
//
// This form looks up every candidate key of every drawn part and indexes only
// those segments for this one search.
//
// Only clips `allowed` allows are searched: `limit` counts only them, and the
// results are those of the unfiltered search that come from them, in the same
// order (frequency still counts over the whole database).
//
// distinct_s, mirror and views: the list is made by searching the drawing
// (and its mirror) deep enough that passing over repeats of a moment leaves
// `limit` results; seen from a view other than the front (or with a view
// tolerance), the shape ranking scores from the frames' vectors (FrameSource),
// every result, the best over the views in range.
std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames, const AllowedClips& allowed = {});

// What a search saw, for benchmarks and diagnostics.
struct SearchCounts {
    long full_matches = 0;     // over the whole database, after min_frames
    long partial_matches = 0;  // of the partial levels enumerated (0 when none was needed)
    int lowest_level = 0;      // fewest matched parts enumerated
    long shape_scored = 0;     // results the shape ranking scored (the rest its run bounds ruled out)
};

// The same search over every segment of a database held in memory
// (segment_index.h), built once and reused by many searches: its cost follows
// the number of results at the levels it enumerates, not the database's size.
std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, const SegmentIndex& index,
                                 FrameSource* frames, SearchCounts* counts = nullptr,
                                 const AllowedClips& allowed = {});

}  // namespace posesketch
