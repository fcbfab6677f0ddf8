// Which frames become queries, and at which drawing levels. Frames are
// stratified by corpus folder (an equal share each, the remainder to the first
// folders in name order), then a clip of the folder and a frame of the clip
// are drawn uniformly; a frame is kept only when it is drawable at every turn
// the levels use, so that every level draws the same frames and the levels
// can be compared query by query.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "corpus.h"
#include "query_generator.h"
#include "quality_scores.h"

namespace posesketch::quality {

struct QuerySource {
    int clip = -1;
    long frame = 0;
    double turn_sign = 1.0;  // +1 turns the performer's right side toward the viewer
};

struct QueryLevel {
    std::string name;  // "jitter 10°", "turn 15°, jitter 10°"
    double jitter_deg = 0.0;
    bool normal_jitter = false;  // jitter_deg is then the standard deviation
    double turn_deg = 0.0;  // magnitude; each query has its own sign
    // For the levels added beside the standard ones (added_levels), which
    // never change the standard levels' sources or drawings:
    bool fixed_turn = false;     // every query turned by turn_deg as is, not by its source's sign
    std::string search_options{};  // members added to every search's options: "\"view_deg\":90"
    std::string needs_option{};  // the search option it needs; skipped with a message while unknown
    int drawings_of = -1;        // searches again the drawings of this standard level
    // The view the search is told (the same as search_options says), for key recall.
    double view_deg = 0.0;
    double view_tolerance_deg = 0.0;
};

// The turn a query of `level` drawn from `source` is drawn with.
double query_turn_deg(const QuerySource& source, const QueryLevel& level);

// Uniform jitter of at most 0, 10, 20 degrees and normal jitter of standard
// deviation 10 (facing the viewer), then turns of 15 and 30 degrees with
// uniform jitter up to 10 (so that the turn's cost reads against the
// jitter-10 row).
std::vector<QueryLevel> standard_levels();

// Levels searched beside the standard ones, numbered after them (their
// random streams follow the standard levels'): the two turned levels' own
// drawings searched again with view_tolerance_deg 30, and a side view (every
// body turned by -90°, that is seen from the performer's left, jitter up to
// 10°) searched with view_deg 90. Sources are the standard ones; a source
// not drawable at the side view is passed over at that level only.
std::vector<QueryLevel> added_levels();

struct SampledSources {
    std::vector<QuerySource> sources;
    long rejected_frames = 0;  // drawn but not drawable (a bone along the line of sight)
};

// count sources, the same for any run with the same corpus and seed. Throws
// std::runtime_error when a folder yields no drawable frame.
SampledSources sample_sources(const Corpus& corpus, int count, std::uint64_t seed,
                              const std::vector<QueryLevel>& levels);

struct Query {
    QuerySource source;
    QueryTarget target;
    DrawnQuery drawn;
};

// The drawing of source number `index` at one level, from its own random
// stream (seed, level, index).
Query make_query(const Corpus& corpus, const QuerySource& source, int index, const QueryLevel& level,
                 int level_index, std::uint64_t seed);

// ---- the mirror level ----

// "wave-right-hand" for "wave-left-hand"; empty for a label without
// "-left-hand" at its end.
std::string right_hand_label(const std::string& left_hand_label);

// count sources from the clips whose content label ends in "-left-hand" and
// whose right-hand label some clip carries (the Bandai Namco takes), spread
// over those clips in turn (in corpus order, from a random start), a frame of
// each drawn uniformly; only frames drawable facing the viewer. Their own
// random stream, so the standard sources stay as they are. Empty when the
// corpus has no such clip.
SampledSources sample_mirror_sources(const Corpus& corpus, int count, std::uint64_t seed);

// The mirror of a drawing (METHOD §7): every left joint swapped with its
// right counterpart and x negated.
DrawnQuery mirrored_drawing(const DrawnQuery& drawn);

}  // namespace posesketch::quality
