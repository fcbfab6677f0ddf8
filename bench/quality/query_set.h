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

struct QueryLevel {
    std::string name;  // "jitter 10°", "turn 15°, jitter 10°"
    double jitter_deg = 0.0;
    bool normal_jitter = false;  // jitter_deg is then the standard deviation
    double turn_deg = 0.0;  // magnitude; each query has its own sign
};

// Uniform jitter of at most 0, 10, 20 degrees and normal jitter of standard
// deviation 10 (facing the viewer), then turns of 15 and 30 degrees with
// uniform jitter up to 10 (so that the turn's cost reads against the
// jitter-10 row).
std::vector<QueryLevel> standard_levels();

struct QuerySource {
    int clip = -1;
    long frame = 0;
    double turn_sign = 1.0;  // +1 turns the performer's right side toward the viewer
};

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

}  // namespace posesketch::quality
