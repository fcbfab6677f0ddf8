// A search for a sequence of drawings (METHOD §7, "Sequences"): pose A, then
// pose B within a second. Each drawing is searched as sketch_search searches
// one (query/search.h), its top pose_limit results its candidate poses; the
// poses are joined in time clip by clip (query/sequence_join.h) and ranked.
// It reads the index and the candidates' runs, never a clip's frames in full.
#pragma once

#include <string>
#include <vector>

#include "features/index_config.h"
#include "query/allowed_clips.h"
#include "query/search_options.h"
#include "query/sequence_join.h"
#include "query/sketch.h"

namespace posesketch {

class SegmentIndex;

constexpr std::size_t kMinSequenceDrawings = 2;
constexpr std::size_t kMaxSequenceDrawings = 8;

// Parses a JSON array of 2 to 8 drawings, each in parse_sketch_json's form.
// Throws std::invalid_argument; a bad drawing's message starts with which one
// it is: "drawing 2 of 3: sketch joint 'head' must be [x, y], got ...".
std::vector<Sketch> parse_sketches_json(const std::string& json_text, const SketchParseOptions& options = {});

// The sequences of sequence_join.h over the drawings' candidate poses, best
// first, up to options.search.limit. Each drawing's candidates are its
// search's top options.pose_limit results (search.h, with `frames` so that
// every pose has its best frame and score, in either ranking); frame times
// come from `frames`. Throws std::invalid_argument for bad options or a bad
// drawing ("drawing 2 of 3: ..."), InconsistentIndex as search() does.
// Only the `allowed` clips are searched (sketch_search's clip_id filter),
// so that pose_limit counts only theirs.
std::vector<SequenceResult> search_sequence(const std::vector<Sketch>& sketches, const SequenceOptions& options,
                                            const IndexConfig& config, const SegmentIndex& index,
                                            FrameSource& frames, const AllowedClips& allowed = {});

}  // namespace posesketch
