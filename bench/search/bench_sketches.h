// The fixed set of drawings the search benchmark times: frames of the
// database's first clips projected on the body's frontal plane (METHOD §4:
// x along left = up × r, y along up), whole figures and arms only, plus five
// drawn by hand (arms raised, T-pose, side kick, bow, both knees raised high,
// which nobody in the corpus does) and two of their arms.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sqlite_api.h"

namespace posesketch::search_bench {

struct BenchSketch {
    std::string name;   // "frame 12:340" or "T-pose"
    std::string joints_json;
    bool arms_only = false;
};

// Frames are drawn with a fixed seed among the clips with the `first_clips`
// lowest clip ids, so that every database built from the same first copy of
// the corpus gets the same drawings. Frames with a bone pointing within about
// six degrees of the line of sight are skipped: nobody can draw them.
std::vector<BenchSketch> make_bench_sketches(sqlite3* db, int whole_figures, int arms_only,
                                             int first_clips, std::uint32_t seed);

}  // namespace posesketch::search_bench
