// Fuzz target for a drawn sketch: parse_sketch_json, the candidate keys of
// every part, both rankings' search over a small index of a generated clip
// (and the shape ranking with the mirror and a range of views), and the
// drawing twice as a sequence; the input read as an array of drawings too.
// Any input either searches or is refused with a short message.
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "../extension/test_clips.h"
#include "fuzz_targets.h"
#include "index/segment_index.h"
#include "ingest/clip_pipeline.h"
#include "query/search.h"
#include "query/sequence.h"
#include "query/sketch.h"

namespace posesketch::fuzz {

namespace {

// A generated walk-like clip as an import indexes it: its segments in a
// SegmentIndex, its frames' vectors for the shape ranking to score.
class IndexedClip final : public ClipSink, public FrameSource {
public:
    IndexedClip() {
        testing::ClipSpec spec;
        spec.frames = 120;
        const std::string text = testing::make_clip(spec).text;
        MemorySource source(text);
        process_clip(source, "walk.bvh", ClipOptions{}, *this);
        index.finish();
    }
    SegmentIndex index;

    void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis) override {}
    void frame(long, const double*, const BoneFrame* features, const std::array<PartKey, kPartCount>*) override {
        if (!features) std::abort();
        frames_.push_back(*features);
    }
    void segment(const Segment& s) override { index.add(s.part, s.key, 1, s.start_frame, s.end_frame, s.directions.data()); }
    void end_clip(const ClipSummary&) override {}

    void frames(std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& out) override {
        if (clip_id != 1 || start_frame < 0 || end_frame >= static_cast<long>(frames_.size())) std::abort();
        out.insert(out.end(), frames_.begin() + start_frame, frames_.begin() + end_frame + 1);
    }
    double frame_time(std::int64_t) override { return 1.0 / 30.0; }
    UpAxis up_axis(std::int64_t) override { return UpAxis::y; }

private:
    std::vector<BoneFrame> frames_;
};

}  // namespace

int sketch(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const bool canvas = size > 0 && (data[size - 1] & 1);
    try {
        const auto drawings = parse_sketches_json(text, SketchParseOptions{canvas});
        if (drawings.size() < kMinSequenceDrawings || drawings.size() > kMaxSequenceDrawings) std::abort();
    } catch (const std::invalid_argument& e) {
        abort_if_long(e.what());
    }
    Sketch parsed;
    try {
        parsed = parse_sketch_json(text, SketchParseOptions{canvas});
    } catch (const std::invalid_argument& e) {
        abort_if_long(e.what());
        return 0;
    }
    const IndexConfig config;
    for (int p = 0; p < kPartCount; ++p) {
        const auto keys = candidate_keys(parsed, static_cast<Part>(p), config, 20.0);
        if (parsed.constrained(static_cast<Part>(p)) == keys.empty()) std::abort();
    }
    static IndexedClip clip;
    // Both rankings; the shape ranking also with the mirror and a range of views.
    for (int variant = 0; variant < 3; ++variant) {
        const RankMode rank = variant == 1 ? RankMode::paper : RankMode::shape;
        SearchOptions options = default_search_options();
        options.rank = rank;
        options.distinct_s = default_distinct_s(rank);
        options.length_weight_deg = default_length_weight_deg(rank);
        options.limit = 50;
        if (variant == 2) {
            options.mirror = true;
            options.view_deg = 40.0;
            options.view_tolerance_deg = 20.0;
        }
        const auto results = search(parsed, options, config, clip.index, &clip);
        if (results.size() > 50) std::abort();
        for (std::size_t i = 0; i < results.size(); ++i) {
            const SearchResult& r = results[i];
            if (r.rank != static_cast<long>(i) + 1 || r.clip_id != 1 || r.start_frame < 0 ||
                r.end_frame < r.start_frame || r.end_frame >= 120 || r.matched_parts < 1 || r.matched_parts > 5)
                std::abort();
        }
    }
    // The same drawing twice: each pose strictly after the one before, within a second.
    SequenceOptions sequence;
    sequence.pose_limit = 50;
    for (const SequenceResult& r : search_sequence({parsed, parsed}, sequence, config, clip.index, clip))
        if (r.clip_id != 1 || r.frames.size() != 2 || r.frames[1] <= r.frames[0] || r.frames[1] - r.frames[0] > 30 ||
            r.start_frame > r.frames[0] || r.end_frame < r.frames[1] || r.end_frame >= 120 || r.matched_parts < 2)
            std::abort();
    return 0;
}

}  // namespace posesketch::fuzz
