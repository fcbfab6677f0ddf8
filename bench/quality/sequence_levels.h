// The sequence levels of the quality benchmark: two and three frames of a
// real clip, 0.3 to 1 s apart, drawn with the same generator as the single
// drawings (jitter 10°), searched as one sketch_sequence; against the
// single-drawing search of the first frame alone, on the same frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "corpus.h"
#include "query_set.h"
#include "search_backend.h"

namespace posesketch::quality {

// One query of a sequence level: the source clip's frames, one per drawing.
struct SequenceQuery {
    int clip = -1;
    std::vector<long> frames;
    std::vector<DrawnQuery> drawn;
    long window_frames = 0;
};

// The sequence of `drawings` frames starting at the source's frame, each
// next one 0.3 to 1 s later (uniform, from the query's own random stream),
// moved back as a whole when it would run past the clip's end; nullopt when
// it cannot fit or a frame of it is not drawable.
std::optional<SequenceQuery> make_sequence_query(const Corpus& corpus, const QuerySource& source, int index,
                                                 int drawings, std::uint64_t seed);

// Whether a sequence result is the query's occurrence: from its clip, its
// span [start_frame, end_frame] holding every source frame (within the
// window). `strict`: each best frame within the window of its source frame.
bool is_occurrence_hit(const SequenceMatch& match, const SequenceQuery& query, bool strict);

// The section for docs/quality-bench.md: per level (2 and 3 drawings) hit@1,
// hit@10 and MRR of sketch_sequence and of sketch_search of the first
// drawing, on the first `count` sources.
std::string sequence_levels_section(const Corpus& corpus, SearchBackend& backend,
                                    const std::vector<QuerySource>& sources, int count, std::uint64_t seed);

}  // namespace posesketch::quality
