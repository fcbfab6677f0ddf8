// A search for a sequence of drawings (sequence.h): each drawing's search,
// its results as candidate poses, and their join in time.
#include "query/sequence.h"

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "json/json_input.h"
#include "query/search.h"

namespace posesketch {
namespace {

std::string drawing_of(std::size_t i, std::size_t n) {
    return "drawing " + std::to_string(i + 1) + " of " + std::to_string(n) + ": ";
}

void check_options(const SequenceOptions& options) {
    // The sequences' limit, checked as the search checks its own.
    if (options.search.limit < 1 || options.search.limit > 100000)
        throw std::invalid_argument("search option 'limit' must lie in [1, 100000], got " +
                                    std::to_string(options.search.limit));
    if (!(options.min_gap_s >= 0.0 && options.min_gap_s <= options.max_gap_s))
        throw std::invalid_argument("search option 'min_gap_s' must lie in [0, max_gap_s], got " +
                                    std::to_string(options.min_gap_s));
    if (options.pose_limit < 1 || options.pose_limit > 100000)
        throw std::invalid_argument("search option 'pose_limit' must lie in [1, 100000], got " +
                                    std::to_string(options.pose_limit));
}

}  // namespace

std::vector<Sketch> parse_sketches_json(const std::string& json_text, const SketchParseOptions& options) {
    const nlohmann::json doc = read_json_input(json_text, "sketches");
    if (!doc.is_array() || doc.size() < kMinSequenceDrawings || doc.size() > kMaxSequenceDrawings)
        throw std::invalid_argument("sketches must be a JSON array of 2 to 8 drawings, got " +
                                    (doc.is_array() ? "an array of " + std::to_string(doc.size())
                                                    : describe_json_value(doc)));
    std::vector<Sketch> sketches;
    for (std::size_t i = 0; i < doc.size(); ++i) {
        try {
            sketches.push_back(parse_sketch_json(doc[i].dump(), options));
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(drawing_of(i, doc.size()) + e.what());
        }
    }
    return sketches;
}

std::vector<SequenceResult> search_sequence(const std::vector<Sketch>& sketches, const SequenceOptions& options,
                                            const IndexConfig& config, const SegmentIndex& index,
                                            FrameSource& frames, const AllowedClips& allowed) {
    if (sketches.size() < kMinSequenceDrawings || sketches.size() > kMaxSequenceDrawings)
        throw std::invalid_argument("a sequence takes 2 to 8 drawings, got " + std::to_string(sketches.size()));
    check_options(options);
    // Each drawing's candidate poses come from its plain search: the join
    // keeps one row per occurrence itself, and re-ranking by drawn lengths
    // reads a frame per pose, which over pose_limit poses would cost more
    // than the whole join (the sequence score is the poses' angle scores).
    SearchOptions each = options.search;
    each.limit = options.pose_limit;
    each.distinct_s = 0.0;
    each.length_weight_deg = 0.0;
    std::vector<std::vector<SequencePose>> poses(sketches.size());
    for (std::size_t i = 0; i < sketches.size(); ++i) {
        std::vector<SearchResult> found;
        try {
            found = search(sketches[i], each, config, index, &frames, nullptr, allowed);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(drawing_of(i, sketches.size()) + e.what());
        }
        poses[i].reserve(found.size());
        for (const SearchResult& r : found)
            poses[i].push_back({r.clip_id, r.start_frame, r.end_frame, r.best_frame, r.score, r.matched_parts});
    }
    return join_sequences(poses, {options.min_gap_s, options.max_gap_s}, options.search.limit,
                          [&](std::int64_t clip) { return frames.frame_time(clip); });
}

}  // namespace posesketch
