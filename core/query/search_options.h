// What a search takes and gives, apart from how it searches (query/search.h):
// its options (and their JSON form, parsed in search_options.cpp), the rows
// it returns, what it saw, and the two sources a search reads through when it
// is not given an index in memory (the SQLite glue implements them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "features/body_frame.h"
#include "features/part_keys.h"
#include "rig/roles.h"

namespace posesketch {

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
    // The shape ranking's score adds this many degrees per unit of length
    // mismatch (query/length_fit.h) at each result's best frame, and the
    // first results are ranked again by it (query/search_passes.h); 0 ranks
    // by the angles alone. Shape ranking only.
    double length_weight_deg = 0.0;

    bool frontal() const { return view_deg == 0.0 && view_tolerance_deg == 0.0; }
};

// The default ranking is the shape ranking: it finds drawn frames far more
// often than the paper's, and scores from the direction cells held in memory,
// its run bounds (query/shape_score.h) leaving it about `limit` runs to score
// (figures: docs/quality-bench.md, docs/search-bench.md). {"rank": "paper"}
// asks for the paper's. Without tolerance_deg the tolerance follows the rank:
// 10° for the paper's (it only gets worse wider), 20° for the shape ranking
// (drawings with more jitter keep their key; docs/quality-bench.md, the
// tolerance sweep).
double default_tolerance_deg(RankMode rank);
SearchOptions default_search_options();

// The default ranking also passes over repeats of one moment: distinct_s
// 0.25, the quality benchmark's "shape distinct" rule (docs/quality-bench.md:
// at or above the shape ranking on every level). The paper ranking keeps
// every result (METHOD §5).
double default_distinct_s(RankMode rank);
// And it weighs drawn lengths: 20° per unit of length mismatch, the weight
// measured on the quality benchmark (docs/quality-bench.md); the paper
// ranking ignores lengths.
double default_length_weight_deg(RankMode rank);

// Parses {"limit": 20, "min_frames": 3, "tolerance_deg": 5, "rank": "paper",
// "y_down": true, "distinct_s": 0, "mirror": true, "view_deg": 90,
// "view_tolerance_deg": 30, "length_weight_deg": 0} onto
// default_search_options(); without tolerance_deg (distinct_s,
// length_weight_deg) it is the rank's default. Throws
// std::invalid_argument on unknown options or values of the wrong type or
// range.
SearchOptions parse_search_options(const std::string& json_text);

// A search for a sequence of drawings (query/sequence.h): each drawing's
// search takes `search` with its limit raised to pose_limit (the candidates
// the join sees), and `search.limit` counts the sequences returned. The best
// frames of consecutive drawings lie min_gap_s to max_gap_s apart (and the
// later one strictly after the earlier).
struct SequenceOptions {
    SearchOptions search = default_search_options();
    long pose_limit = 1000;
    double min_gap_s = 0.0;
    double max_gap_s = 1.0;
};

// Parses the search options above plus "max_gap_s", "min_gap_s" (seconds in
// [0, 60], min_gap_s at most max_gap_s) and "pose_limit" (whole, [1, 100000]).
// Throws std::invalid_argument as parse_search_options does.
SequenceOptions parse_sequence_options(const std::string& json_text);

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

// What a search saw, for benchmarks and diagnostics.
struct SearchCounts {
    long full_matches = 0;     // over the whole database, after min_frames
    long partial_matches = 0;  // of the partial levels enumerated (0 when none was needed)
    int lowest_level = 0;      // fewest matched parts enumerated
    long shape_scored = 0;     // results the shape ranking scored (the rest its run bounds ruled out)
};

// The stored segments of one (part, key), for a search that indexes only the
// candidate segments (search(..., SegmentSource&, ...)).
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

}  // namespace posesketch
