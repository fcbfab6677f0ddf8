// The search of METHOD §5 over any SegmentSource. See search.h for how full
// and partial matches are enumerated.
#include "search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include "interval_join.h"
#include "ranking.h"

namespace posesketch {
namespace {

using Combination = std::pair<PartMask, std::array<PartKey, kPartCount>>;

Combination combination_of(const MatchInterval& m) {
    Combination c{m.parts, {}};
    for (int p = 0; p < kPartCount; ++p)
        if (m.parts & (1u << p)) c.second[p] = m.keys[p];
    return c;
}

std::string part_names(PartMask mask) {
    std::string names;
    for (int p = 0; p < kPartCount; ++p) {
        if (!(mask & (1u << p))) continue;
        if (!names.empty()) names += ",";
        names += part_name(static_cast<Part>(p));
    }
    return names;
}

void check_options(const SearchOptions& options) {
    if (options.limit < 1 || options.limit > 100000)
        throw std::invalid_argument("search option 'limit' must lie in [1, 100000], got " +
                                    std::to_string(options.limit));
    if (options.min_frames < 1)
        throw std::invalid_argument("search option 'min_frames' must be at least 1, got " +
                                    std::to_string(options.min_frames));
    if (!(options.tolerance_deg >= 0.0 && options.tolerance_deg <= 45.0))
        throw std::invalid_argument("search option 'tolerance_deg' must lie in [0, 45], got " +
                                    std::to_string(options.tolerance_deg));
}

// Shared so that a part joined with an undrawn one passes through uncopied.
using List = std::shared_ptr<const std::vector<MatchInterval>>;

// An unconstrained part (null) restricts nothing.
List join(const List& a, const List& b) {
    if (!a) return b;
    if (!b) return a;
    return std::make_shared<const std::vector<MatchInterval>>(interval_join(*a, *b));
}

struct Candidate {
    MatchInterval match;
    SearchResult result;
};

// Fetches and scores the frames of a run against the drawing.
class ShapeScorer {
public:
    ShapeScorer(const Sketch& sketch, FrameSource& frames) : sketch_(sketch), frames_(frames) {}

    ShapeFit fit(std::int64_t clip_id, long start_frame, long end_frame) {
        buffer_.clear();
        frames_.frames(clip_id, start_frame, end_frame, buffer_);
        const auto expected = static_cast<std::size_t>(end_frame - start_frame + 1);
        if (buffer_.size() != expected)
            throw std::runtime_error("frame vectors of clip " + std::to_string(clip_id) +
                                     " frames " + std::to_string(start_frame) + ".." +
                                     std::to_string(end_frame) + " are missing (got " +
                                     std::to_string(buffer_.size()) + " of " +
                                     std::to_string(expected) + "); rebuild the index");
        return best_shape_fit(sketch_, buffer_, start_frame, up_axis(clip_id));
    }

private:
    UpAxis up_axis(std::int64_t clip_id) {
        auto it = up_axes_.find(clip_id);
        if (it == up_axes_.end()) it = up_axes_.emplace(clip_id, frames_.up_axis(clip_id)).first;
        return it->second;
    }

    const Sketch& sketch_;
    FrameSource& frames_;
    std::vector<BoneFrame> buffer_;
    std::unordered_map<std::int64_t, UpAxis> up_axes_;
};

}  // namespace

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames) {
    check_options(options);
    if (options.rank == RankMode::shape && !frames)
        throw std::invalid_argument(
            "rank \"shape\" needs the frames' bone vectors, and none are available");

    // Per drawn part: the union of its segments over every candidate key.
    PartMask drawn = 0;
    std::array<List, kPartCount> per_part;
    std::vector<ClipInterval> found;
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!sketch.constrained(part)) continue;
        drawn |= part_bit(part);
        const auto keys = candidate_keys(sketch, part, config, options.tolerance_deg);
        found.clear();
        for (PartKey key : keys) segments.lookup(part, key, found);
        per_part[p] = std::make_shared<const std::vector<MatchInterval>>(union_of_segments(part, found));
    }
    if (!drawn)
        throw std::invalid_argument("sketch has nothing to match: no part is fully drawn");

    const auto part_list = [&](Part p) -> const List& { return per_part[static_cast<int>(p)]; };
    const List arms = join(part_list(Part::right_arm), part_list(Part::left_arm));
    const List legs = join(part_list(Part::right_leg), part_list(Part::left_leg));
    const List limbs = join(arms, legs);
    const List full = join(limbs, part_list(Part::torso));

    std::vector<MatchInterval> matches;
    matches.reserve(full->size());
    for (const auto& m : *full)
        if (m.frame_count() >= options.min_frames) matches.push_back(m);

    if (static_cast<long>(matches.size()) < options.limit && part_count(drawn) > 1) {
        std::vector<const std::vector<MatchInterval>*> lists;
        for (const auto& l : per_part)
            if (l) lists.push_back(l.get());
        const auto pieces = overlay(lists);
        matches.reserve(matches.size() + pieces.size());
        for (const auto& piece : pieces)
            if (piece.parts != drawn && piece.frame_count() >= options.min_frames)
                matches.push_back(piece);
    }

    std::map<Combination, long> frequency;
    for (const auto& m : matches) ++frequency[combination_of(m)];

    // Only the levels (numbers of matched parts) that reach into the first
    // `limit` results need scoring; every lower level ranks after them all.
    std::stable_sort(matches.begin(), matches.end(), [](const MatchInterval& a, const MatchInterval& b) {
        return part_count(a.parts) > part_count(b.parts);
    });
    std::size_t needed = 0;
    while (needed < matches.size()) {
        const int level = part_count(matches[needed].parts);
        if (static_cast<long>(needed) >= options.limit) break;
        while (needed < matches.size() && part_count(matches[needed].parts) == level) ++needed;
    }

    std::optional<ShapeScorer> scorer;
    if (frames) scorer.emplace(sketch, *frames);

    std::vector<Candidate> candidates;
    candidates.reserve(needed);
    for (std::size_t i = 0; i < needed; ++i) {
        const MatchInterval& m = matches[i];
        Candidate c{m, {}};
        c.result.clip_id = m.clip_id;
        c.result.start_frame = m.start_frame;
        c.result.end_frame = m.end_frame;
        c.result.matched_parts = part_count(m.parts);
        c.result.frequency = frequency[combination_of(m)];
        c.result.score = std::numeric_limits<double>::quiet_NaN();
        c.result.best_frame = m.start_frame + (m.end_frame - m.start_frame) / 2;
        if (options.rank == RankMode::shape) {
            const ShapeFit fit = scorer->fit(m.clip_id, m.start_frame, m.end_frame);
            c.result.score = fit.score;
            c.result.best_frame = fit.best_frame;
        }
        candidates.push_back(std::move(c));
    }

    std::sort(candidates.begin(), candidates.end(), [&](const Candidate& a, const Candidate& b) {
        return ranks_before(a.result, b.result, options.rank);
    });
    if (static_cast<long>(candidates.size()) > options.limit) candidates.resize(options.limit);

    const std::string unconstrained = part_names(~drawn & ((1u << kPartCount) - 1));
    std::vector<SearchResult> results;
    results.reserve(candidates.size());
    for (auto& c : candidates) {
        SearchResult r = std::move(c.result);
        r.rank = static_cast<long>(results.size()) + 1;
        r.parts = part_names(c.match.parts);
        r.unconstrained = unconstrained;
        if (options.rank == RankMode::paper && scorer) {
            const ShapeFit fit = scorer->fit(r.clip_id, r.start_frame, r.end_frame);
            r.score = fit.score;
            r.best_frame = fit.best_frame;
        }
        results.push_back(std::move(r));
    }
    return results;
}

}  // namespace posesketch
