// The core search over the corpus in memory: a SegmentSource and a
// FrameSource made from what process_clip produced, clip id = corpus index.
#include <algorithm>
#include <map>
#include <memory>
#include <utility>

#include "index/segment_index.h"
#include "query/search.h"
#include "query/sequence.h"
#include "search_backend.h"

namespace posesketch::quality {
namespace {

class CoreBackend final : public SearchBackend, private SegmentSource, private FrameSource {
public:
    CoreBackend(const Corpus& corpus, const IndexConfig& config) : corpus_(corpus), config_(config) {
        // Clips in corpus order and segments in time order within a clip give
        // the (clip, start) order lookup promises.
        for (int c = 0; c < static_cast<int>(corpus.clips.size()); ++c)
            for (const auto& s : corpus.clips[c].segments)
                by_key_[{s.part, s.key}].push_back({c, s.start_frame, s.end_frame, s.key, s.directions});
        for (auto& [key, list] : by_key_)
            std::sort(list.begin(), list.end(), [](const ClipInterval& a, const ClipInterval& b) {
                return a.clip_id != b.clip_id ? a.clip_id < b.clip_id : a.start_frame < b.start_frame;
            });
    }

    std::vector<RankedResult> search(const DrawnQuery& query, const std::string& options_json) override {
        const SearchOptions options = parse_search_options(options_json);
        const auto found = posesketch::search(query.sketch, options, config_, *this, this);
        std::vector<RankedResult> out;
        out.reserve(found.size());
        for (const auto& r : found) {
            RankedResult x;
            x.clip = static_cast<int>(r.clip_id);
            x.start_frame = r.start_frame;
            x.end_frame = r.end_frame;
            x.best_frame = r.best_frame;
            x.matched_parts = r.matched_parts;
            x.mirrored = r.mirrored;
            x.score = r.score;
            out.push_back(x);
        }
        return out;
    }

    // Over every segment in memory, as sketch_sequence searches; built on first use.
    std::vector<SequenceMatch> sequence(const std::vector<DrawnQuery>& drawings,
                                        const std::string& options_json) override {
        if (!index_) {
            index_ = std::make_unique<SegmentIndex>();
            for (int c = 0; c < static_cast<int>(corpus_.clips.size()); ++c)
                for (const auto& s : corpus_.clips[c].segments)
                    index_->add(s.part, s.key, c, s.start_frame, s.end_frame,
                                s.directions.empty() ? nullptr : s.directions.data());
            index_->finish();
        }
        std::vector<Sketch> sketches;
        for (const auto& d : drawings) sketches.push_back(d.sketch);
        std::vector<SequenceMatch> out;
        for (const auto& r : search_sequence(sketches, parse_sequence_options(options_json), config_, *index_, *this))
            out.push_back({static_cast<int>(r.clip_id), r.start_frame, r.end_frame, r.frames});
        return out;
    }

    const IndexConfig& index_config() const override { return config_; }
    std::string description() const override { return "core search in process (corpus in memory)"; }

private:
    void lookup(Part part, PartKey key, std::vector<ClipInterval>& out) override {
        const auto it = by_key_.find({part, key});
        if (it != by_key_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }

    void frames(std::int64_t clip_id, long start_frame, long end_frame,
                std::vector<BoneFrame>& out) override {
        const auto& poses = corpus_.clips.at(static_cast<std::size_t>(clip_id)).poses;
        for (long f = start_frame; f <= end_frame; ++f) out.push_back(poses.at(static_cast<std::size_t>(f)).frame);
    }
    double frame_time(std::int64_t clip_id) override {
        return corpus_.clips.at(static_cast<std::size_t>(clip_id)).frame_time;
    }
    UpAxis up_axis(std::int64_t clip_id) override {
        return corpus_.clips.at(static_cast<std::size_t>(clip_id)).up;
    }

    const Corpus& corpus_;
    IndexConfig config_;
    std::map<std::pair<Part, PartKey>, std::vector<ClipInterval>> by_key_;
    std::unique_ptr<SegmentIndex> index_;
};

}  // namespace

std::unique_ptr<SearchBackend> make_core_backend(const Corpus& corpus, const IndexConfig& config) {
    return std::make_unique<CoreBackend>(corpus, config);
}

}  // namespace posesketch::quality
