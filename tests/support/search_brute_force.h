// The search's brute force and the random data it is run on, shared by the
// tests of the search and of the sequences built on it (tests/core/query/):
// clips as random walks of per-frame keys, bone vectors made up per frame,
// their segments cut with SegmentBuilder, and every result a search may
// return scanned frame by frame.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "features/direction_cells.h"
#include "features/index_config.h"
#include "features/segments.h"
#include "index/segment_index.h"
#include "query/search_options.h"
#include "query/sketch.h"

namespace posesketch::search_testing {

inline constexpr double kPi = 3.14159265358979323846;

using FrameKeys = std::array<PartKey, kPartCount>;

struct Clip {
    std::int64_t id;
    std::vector<FrameKeys> keys;
    UpAxis up = UpAxis::y;
};

// Bone vectors made up per (clip, frame), the same on every call.
class SyntheticFrames : public FrameSource {
public:
    explicit SyntheticFrames(const std::vector<Clip>& clips) {
        for (const Clip& c : clips) up_[c.id] = c.up;
    }
    static BoneFrame frame(std::int64_t clip, long f, UpAxis up);
    void frames(std::int64_t clip, long start, long end, std::vector<BoneFrame>& out) override {
        ++calls;
        for (long f = start; f <= end; ++f) out.push_back(frame(clip, f, up_.at(clip)));
    }
    double frame_time(std::int64_t) override { return 1.0 / 30.0; }
    UpAxis up_axis(std::int64_t clip) override { return up_.at(clip); }
    long calls = 0;

private:
    std::map<std::int64_t, UpAxis> up_;
};


class MemorySegments : public SegmentSource {
public:
    MemorySegments(const std::vector<Clip>& clips, long min_frames);
    void lookup(Part part, PartKey key, std::vector<ClipInterval>& out) override {
        ++lookups;
        auto it = by_key_.find({part, key});
        if (it != by_key_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
    long lookups = 0;

private:
    std::map<std::pair<Part, PartKey>, std::vector<ClipInterval>> by_key_;
};

struct Expected {
    std::int64_t clip;
    long start, end;
    unsigned parts;
    std::vector<PartKey> keys;  // of the matched parts, in Part order
    long frequency = 0;
    double score = NAN;
    long best = 0;
};

// Each bone's direction cell on frame f of a clip, for the segments.
std::array<DirectionCell, kBoneCount> directions_of(const Clip& clip, long f);
// A clip's segments with their frames' direction cells, handed to `sink`.
void cut_segments(const Clip& clip, long min_frames, const SegmentBuilder::Sink& sink);
// Every segment of the clips, candidate or not, as the SQL glue holds them.
void index_every_segment(const std::vector<Clip>& clips, long min_frames, SegmentIndex& index);

// The shape score of a frame written out independently of query/shape_score.h,
// and seen from view 90, 180 or -90 (METHOD §7) over the unrounded vectors.
double brute_shape(const Sketch& s, const BoneFrame& f, UpAxis up_axis);
double brute_viewed_shape(const Sketch& s, const BoneFrame& f, UpAxis up_axis, double view_deg);
// Part names of a mask, comma-separated in Part order; how many parts it holds.
std::string names(unsigned mask);
int bits(unsigned m);

// Every result the search may return (up to options.limit), scanned frame by
// frame: maximal runs of one set of matched parts with unchanged keys, then
// METHOD §5's order. Scored (and best frames found) only when frames is given.
// With `allowed`, only those clips' results (frequencies still count every
// clip); options.view_deg, when not 0, one brute_viewed_shape knows.
// options.distinct_s and mirror are not written out: leave them off.
std::vector<Expected> brute_force(const Sketch& sketch, const SearchOptions& options,
                                  const IndexConfig& config, const std::vector<Clip>& clips,
                                  long index_min_frames, FrameSource* frames,
                                  const std::set<std::int64_t>* allowed = nullptr);

glm::dvec2 random_point(std::mt19937& rng);
// A drawing with at least one constrained part, sometimes a bone on a cell edge.
Sketch random_sketch(std::mt19937& rng);
IndexConfig random_config(std::mt19937& rng);
PartKey random_key(std::mt19937& rng, const IndexConfig& config, Part p);
// One to five clips whose keys random-walk, taking the sketch's candidates often.
std::vector<Clip> random_clips(std::mt19937& rng, const Sketch& sketch, const IndexConfig& config,
                               double tolerance);

}  // namespace posesketch::search_testing
