// The search against a brute-force scan of per-frame keys: random sketches,
// random walks of keys over several clips, segments built with SegmentBuilder
// into an in-memory SegmentSource.
#include "query/search.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "features/frontal_projection.h"
#include "features/segments.h"
#include "index/segment_index.h"
#include "query/view_score.h"

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;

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
    static BoneFrame frame(std::int64_t clip, long f, UpAxis up) {
        std::mt19937 rng(static_cast<unsigned>(clip * 100003 + f));
        std::normal_distribution<float> g;
        BoneFrame bf{};
        for (auto& b : bf.bones) b = glm::vec3(g(rng), g(rng), g(rng));
        const glm::vec3 u = up == UpAxis::y ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1);
        glm::vec3 r(g(rng), g(rng), g(rng));
        r -= u * glm::dot(r, u);
        bf.root_vector = glm::normalize(r);
        return bf;
    }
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

// Each bone's direction cell on frame f of a clip, for the segments.
std::array<DirectionCell, kBoneCount> directions_of(const Clip& clip, long f) {
    return frame_direction_cells(SyntheticFrames::frame(clip.id, f, clip.up), clip.up);
}

// A clip's segments with their frames' direction cells, handed to `sink`.
void cut_segments(const Clip& clip, long min_frames, const SegmentBuilder::Sink& sink) {
    SegmentBuilder builder(min_frames, sink);
    for (std::size_t f = 0; f < clip.keys.size(); ++f) {
        const auto directions = directions_of(clip, static_cast<long>(f));
        builder.add_frame(clip.keys[f], &directions);
    }
    builder.finish();
}

class MemorySegments : public SegmentSource {
public:
    MemorySegments(const std::vector<Clip>& clips, long min_frames) {
        for (const Clip& clip : clips)  // in increasing clip order
            cut_segments(clip, min_frames, [&](const Segment& s) {
                by_key_[{s.part, s.key}].push_back({clip.id, s.start_frame, s.end_frame, s.key, s.directions});
            });
        for (auto& [k, v] : by_key_)
            std::sort(v.begin(), v.end(), [](const ClipInterval& a, const ClipInterval& b) {
                return std::tie(a.clip_id, a.start_frame) < std::tie(b.clip_id, b.start_frame);
            });
    }
    void lookup(Part part, PartKey key, std::vector<ClipInterval>& out) override {
        ++lookups;
        auto it = by_key_.find({part, key});
        if (it != by_key_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
    long lookups = 0;

private:
    std::map<std::pair<Part, PartKey>, std::vector<ClipInterval>> by_key_;
};

// The shape distance written out independently: acos of normalized dot
// products, frontal plane from r and up.
// The shape score written out: each drawn bone against the middle of the
// 65536th of the circle that the frame's bone, projected on the frontal
// plane, points into (the index keeps no finer direction; the directions of
// cell 0, which marks "no direction", are kept in cell 1).
double brute_shape(const Sketch& s, const BoneFrame& f, UpAxis up_axis) {
    const glm::dvec3 up = up_axis == UpAxis::y ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    const glm::dvec3 left = glm::normalize(glm::cross(up, glm::dvec3(f.root_vector)));
    const double cell_deg = 360.0 / 65536.0;
    double sum = 0.0;
    int n = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = s.bone(Bone(b));
        if (!d) continue;
        const glm::dvec3 v(f.bones[b]);
        double frame_deg = std::atan2(glm::dot(v, up), glm::dot(v, left)) * 180.0 / kPi;
        if (frame_deg < 0) frame_deg += 360.0;
        const double cell = std::max(1.0, std::floor(frame_deg / cell_deg));
        const double drawn_deg = std::atan2(d->y, d->x) * 180.0 / kPi;
        sum += std::fabs(std::remainder(drawn_deg - (cell + 0.5) * cell_deg, 360.0));
        ++n;
    }
    return sum / n;
}

struct Expected {
    std::int64_t clip;
    long start, end;
    unsigned parts;
    std::vector<PartKey> keys;  // of the matched parts, in Part order
    long frequency = 0;
    double score = NAN;
    long best = 0;
};

std::string names(unsigned mask) {
    std::string s;
    for (int p = 0; p < kPartCount; ++p)
        if (mask & (1u << p)) s += (s.empty() ? "" : ",") + std::string(part_name(Part(p)));
    return s;
}

int bits(unsigned m) { return __builtin_popcount(m); }

// The shape score seen from view ψ written out from METHOD §7 for the views
// where the picture plane's x is one body axis: ψ = 90 sees -forward, 180
// sees -left, -90 sees forward. Over the unrounded vectors.
double brute_viewed_shape(const Sketch& s, const BoneFrame& f, UpAxis up_axis, double view_deg) {
    const glm::dvec3 up = up_axis == UpAxis::y ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    const glm::dvec3 forward = glm::normalize(glm::dvec3(f.root_vector));  // already level
    const glm::dvec3 left = glm::cross(up, forward);
    const glm::dvec3 x_axis = view_deg == 90.0 ? -forward : view_deg == 180.0 ? -left : forward;
    double sum = 0.0;
    int n = 0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = s.bone(Bone(b));
        if (!d) continue;
        const glm::dvec3 v(f.bones[b]);
        const double seen = std::atan2(glm::dot(v, up), glm::dot(v, x_axis));
        sum += std::fabs(std::remainder(std::atan2(d->y, d->x) - seen, 2 * kPi)) * 180.0 / kPi;
        ++n;
    }
    return sum / n;
}

// Every result the search may return, scanned frame by frame: maximal runs of
// one set of matched parts with unchanged keys, then METHOD §5's order. With
// `allowed`, only those clips' results are returned (frequencies still count
// every clip); options.view_deg, when not 0, must be one brute_viewed_shape
// knows.
std::vector<Expected> brute_force(const Sketch& sketch, const SearchOptions& options,
                                  const IndexConfig& config, const std::vector<Clip>& clips,
                                  long index_min_frames, FrameSource* frames,
                                  const std::set<std::int64_t>* allowed = nullptr) {
    unsigned drawn = 0;
    std::array<std::set<PartKey>, kPartCount> candidates;
    for (int p = 0; p < kPartCount; ++p) {
        if (!sketch.constrained(Part(p))) continue;
        drawn |= 1u << p;
        const auto keys =
            candidate_keys(sketch, Part(p), config, options.tolerance_deg, SketchView{options.view_deg, 0.0});
        candidates[p].insert(keys.begin(), keys.end());
    }
    std::vector<Expected> runs;
    for (const Clip& clip : clips) {
        const long n = static_cast<long>(clip.keys.size());
        // A frame whose key run is shorter than the index keeps has no segment.
        std::vector<std::array<bool, kPartCount>> indexed(n);
        for (int p = 0; p < kPartCount; ++p)
            for (long f = 0; f < n;) {
                long g = f;
                while (g < n && clip.keys[g][p] == clip.keys[f][p]) ++g;
                for (long h = f; h < g; ++h) indexed[h][p] = g - f >= index_min_frames;
                f = g;
            }
        unsigned prev_mask = 0;
        std::vector<PartKey> prev_keys;
        for (long f = 0; f <= n; ++f) {
            unsigned mask = 0;
            std::vector<PartKey> keys;
            if (f < n)
                for (int p = 0; p < kPartCount; ++p)
                    if ((drawn >> p & 1) && indexed[f][p] && candidates[p].count(clip.keys[f][p])) {
                        mask |= 1u << p;
                        keys.push_back(clip.keys[f][p]);
                    }
            if (mask != prev_mask || keys != prev_keys) {
                if (prev_mask) runs.back().end = f - 1;
                if (mask) runs.push_back({clip.id, f, f, mask, keys});
            }
            prev_mask = mask;
            prev_keys = keys;
        }
    }
    const auto is_allowed = [&](std::int64_t clip) { return !allowed || allowed->count(clip) > 0; };
    std::vector<Expected> kept;
    long full = 0;
    for (const auto& r : runs)
        if (r.parts == drawn && r.end - r.start + 1 >= options.min_frames) {
            kept.push_back(r);
            full += is_allowed(r.clip);
        }
    if (full < options.limit)
        for (const auto& r : runs)
            if (r.parts != drawn && r.end - r.start + 1 >= options.min_frames) kept.push_back(r);
    std::map<std::pair<unsigned, std::vector<PartKey>>, long> freq;
    for (const auto& r : kept) ++freq[{r.parts, r.keys}];
    kept.erase(std::remove_if(kept.begin(), kept.end(), [&](const Expected& r) { return !is_allowed(r.clip); }),
               kept.end());
    std::map<std::int64_t, UpAxis> up;
    for (const Clip& c : clips) up[c.id] = c.up;
    for (auto& r : kept) {
        r.frequency = freq[{r.parts, r.keys}];
        r.best = r.start + (r.end - r.start) / 2;
        if (frames) {
            r.score = INFINITY;
            for (long f = r.start; f <= r.end; ++f) {
                const BoneFrame frame = SyntheticFrames::frame(r.clip, f, up[r.clip]);
                const double s = options.view_deg == 0.0 ? brute_shape(sketch, frame, up[r.clip])
                                                         : brute_viewed_shape(sketch, frame, up[r.clip], options.view_deg);
                if (s < r.score) {
                    r.score = s;
                    r.best = f;
                }
            }
        }
    }
    std::sort(kept.begin(), kept.end(), [&](const Expected& a, const Expected& b) {
        const long da = a.end - a.start, db = b.end - b.start;
        if (options.rank == RankMode::paper)
            return std::make_tuple(-bits(a.parts), -a.frequency, -da, a.clip, a.start) <
                   std::make_tuple(-bits(b.parts), -b.frequency, -db, b.clip, b.start);
        return std::make_tuple(-bits(a.parts), a.score, a.clip, a.start) <
               std::make_tuple(-bits(b.parts), b.score, b.clip, b.start);
    });
    if (static_cast<long>(kept.size()) > options.limit) kept.resize(options.limit);
    return kept;
}

glm::dvec2 random_point(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-100.0, 100.0);
    return {u(rng), u(rng)};
}

Sketch random_sketch(std::mt19937& rng) {
    for (;;) {
        Sketch s;
        const double drop = (rng() % 3) * 0.1;  // 0, 10 or 20 % of joints left out
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (auto& j : s.joints)
            if (u(rng) >= drop) j = random_point(rng);
        // Sometimes a drawn bone exactly vertical or horizontal, on a cell edge.
        if (rng() % 4 == 0 && s.joints[int(Role::right_elbow)] && s.joints[int(Role::right_wrist)])
            s.joints[int(Role::right_wrist)]->x = s.joints[int(Role::right_elbow)]->x;
        if (rng() % 4 == 0 && s.joints[int(Role::pelvis)] && s.joints[int(Role::neck)])
            s.joints[int(Role::neck)]->y = s.joints[int(Role::pelvis)]->y;
        for (int p = 0; p < kPartCount; ++p)
            if (s.constrained(Part(p))) return s;
    }
}

IndexConfig random_config(std::mt19937& rng) {
    IndexConfig c;
    switch (rng() % 4) {
        case 0: break;  // the paper's 90-degree cells
        case 1:
            for (auto& part : c.cells) part = {BoneCells{60.0, 45.0}, BoneCells{60.0, 45.0}};
            break;
        case 2:
            // The torso's own cap: the other parts keep none.
            c.cells[int(Part::torso)] = {BoneCells{90.0, 30.0}, BoneCells{90.0, 30.0}};
            c.part_polar_cap_deg[int(Part::torso)] = 15.0;
            break;
        default:
            for (auto& part : c.cells) part = {BoneCells{120.0, 60.0}, BoneCells{45.0, 90.0}};
            c.polar_cap_deg = 20.0;
    }
    return c;
}

// A random key valid under the config.
PartKey random_key(std::mt19937& rng, const IndexConfig& config, Part p) {
    KeyCells cells{};
    const auto& pc = config.cells[int(p)];
    for (int b = 0; b < 2; ++b) {
        const int h = horizontal_cell_count(pc[b].horizontal_deg) + (config.polar_cap_for(p) > 0 ? 1 : 0);
        cells[2 * b] = rng() % h;
        cells[2 * b + 1] = rng() % vertical_cell_count(pc[b].vertical_deg);
    }
    return pack_key(cells);
}

// Keys random-walk over the clips: a part keeps its key for a while, then
// takes a candidate of the sketch half the time, some other key otherwise.
std::vector<Clip> random_clips(std::mt19937& rng, const Sketch& sketch, const IndexConfig& config,
                               double tolerance) {
    std::array<std::vector<PartKey>, kPartCount> candidates;
    for (int p = 0; p < kPartCount; ++p) candidates[p] = candidate_keys(sketch, Part(p), config, tolerance);
    std::vector<Clip> clips;
    const int count = 1 + rng() % 5;
    std::int64_t id = 1 + rng() % 3;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int c = 0; c < count; ++c) {
        Clip clip;
        clip.id = id;
        id += 1 + rng() % 4;
        clip.up = rng() % 2 ? UpAxis::y : UpAxis::z;
        const long frames = 1 + rng() % 200;
        FrameKeys k{};
        for (long f = 0; f < frames; ++f) {
            for (int p = 0; p < kPartCount; ++p) {
                if (f > 0 && u(rng) < 0.8) continue;
                if (!candidates[p].empty() && u(rng) < 0.6)
                    k[p] = candidates[p][rng() % candidates[p].size()];
                else
                    k[p] = random_key(rng, config, Part(p));
            }
            clip.keys.push_back(k);
        }
        clips.push_back(std::move(clip));
    }
    return clips;
}

void expect_same(const std::vector<SearchResult>& got, const std::vector<Expected>& want,
                 const Sketch& sketch, bool scored, const std::string& context) {
    ASSERT_EQ(got.size(), want.size()) << context;
    unsigned drawn = 0;
    for (int p = 0; p < kPartCount; ++p)
        if (sketch.constrained(Part(p))) drawn |= 1u << p;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const SearchResult& g = got[i];
        const Expected& w = want[i];
        const std::string at = context + " result " + std::to_string(i);
        ASSERT_EQ(g.rank, long(i) + 1) << at;
        ASSERT_EQ(g.clip_id, w.clip) << at;
        ASSERT_EQ(g.start_frame, w.start) << at;
        ASSERT_EQ(g.end_frame, w.end) << at;
        ASSERT_EQ(g.parts, names(w.parts)) << at;
        ASSERT_EQ(g.matched_parts, bits(w.parts)) << at;
        ASSERT_EQ(g.unconstrained, names(~drawn & 31u)) << at;
        ASSERT_EQ(g.frequency, w.frequency) << at;
        ASSERT_EQ(g.best_frame, w.best) << at;
        if (scored)
            ASSERT_NEAR(g.score, w.score, 1e-6) << at;
        else
            ASSERT_TRUE(std::isnan(g.score)) << at;
    }
}

TEST(Search, MatchesABruteForceScanOfPerFrameKeys) {
    std::mt19937 rng(2024);
    long full_results = 0, partial_results = 0, truncated = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const Sketch sketch = random_sketch(rng);
        const IndexConfig config = random_config(rng);
        SearchOptions options;
        const double tolerances[] = {0.0, 5.0, 10.0, 30.0};
        options.tolerance_deg = tolerances[rng() % 4];
        options.min_frames = (rng() % 3 == 0) ? 1 + rng() % 4 : 1;
        options.limit = 100000;
        const long index_min = (rng() % 3 == 0) ? 1 + rng() % 3 : 1;
        const auto clips = random_clips(rng, sketch, config, options.tolerance_deg);
        MemorySegments segments(clips, index_min);

        const auto want = brute_force(sketch, options, config, clips, index_min, nullptr);
        const auto got = search(sketch, options, config, segments, nullptr);
        const std::string context = "trial " + std::to_string(trial);
        expect_same(got, want, sketch, false, context);
        int drawn = 0;
        for (int p = 0; p < kPartCount; ++p) drawn += sketch.constrained(Part(p));
        for (const auto& r : got) (r.matched_parts == drawn ? full_results : partial_results) += 1;

        // A small limit returns a prefix of the same ranking.
        options.limit = 1 + rng() % 12;
        const auto few = search(sketch, options, config, segments, nullptr);
        expect_same(few, brute_force(sketch, options, config, clips, index_min, nullptr), sketch, false,
                    context + " limit " + std::to_string(options.limit));
        truncated += few.size() < got.size();
    }
    // The random data must exercise both kinds of result and the limit.
    EXPECT_GT(full_results, 1000);
    EXPECT_GT(partial_results, 1000);
    EXPECT_GT(truncated, 100);
}

// Every segment of the clips, candidate or not, as the SQL glue holds them.
void index_every_segment(const std::vector<Clip>& clips, long min_frames, SegmentIndex& index) {
    for (const Clip& clip : clips)
        cut_segments(clip, min_frames, [&](const Segment& s) {
            index.add(s.part, s.key, clip.id, s.start_frame, s.end_frame, s.directions.data());
        });
    index.finish();
}

long brute_full_count(const std::vector<Expected>& every_result, const Sketch& sketch) {
    unsigned drawn = 0;
    for (int p = 0; p < kPartCount; ++p)
        if (sketch.constrained(Part(p))) drawn |= 1u << p;
    long n = 0;
    for (const auto& r : every_result) n += r.parts == drawn;
    return n;
}

// One index of the whole database serves many different drawings, each one
// matching the brute force, with the counts it reports.
TEST(Search, IndexOfEverySegmentMatchesABruteForceForManySketches) {
    std::mt19937 rng(31337);
    long partial_levels = 0, limited = 0;
    for (int database = 0; database < 40; ++database) {
        const IndexConfig config = random_config(rng);
        const double tolerance = (rng() % 2) ? 10.0 : 0.0;
        const long index_min = (rng() % 3 == 0) ? 1 + rng() % 3 : 1;
        // The clips lean toward the first sketch's candidates; the others match less.
        const Sketch first = random_sketch(rng);
        const auto clips = random_clips(rng, first, config, tolerance);
        SegmentIndex index;
        index_every_segment(clips, index_min, index);
        SyntheticFrames frames(clips);
        for (int s = 0; s < 12; ++s) {
            const Sketch sketch = s == 0 ? first : random_sketch(rng);
            SearchOptions options;
            options.tolerance_deg = tolerance;
            options.min_frames = (rng() % 3 == 0) ? 1 + rng() % 4 : 1;
            options.limit = (rng() % 2) ? 100000 : 1 + rng() % 15;
            options.rank = (rng() % 3 == 0) ? RankMode::shape : RankMode::paper;
            const bool scored = rng() % 2 || options.rank == RankMode::shape;
            const std::string context = "database " + std::to_string(database) + " sketch " + std::to_string(s);
            SearchCounts counts;
            const auto got = search(sketch, options, config, index, scored ? &frames : nullptr, &counts);
            expect_same(got, brute_force(sketch, options, config, clips, index_min, scored ? &frames : nullptr), sketch,
                        scored, context);
            SearchOptions everything = options;
            everything.limit = 100000;
            everything.rank = RankMode::paper;
            const auto all = brute_force(sketch, everything, config, clips, index_min, nullptr);
            EXPECT_EQ(counts.full_matches, brute_full_count(all, sketch)) << context;
            partial_levels += counts.partial_matches > 0;
            limited += static_cast<long>(got.size()) == options.limit;
        }
    }
    EXPECT_GT(partial_levels, 100);
    EXPECT_GT(limited, 50);
}

// Frames whose bones wander smoothly, keyed as an import keys them: here the
// segments' arcs are narrow, so the shape ranking's bounds prune. Its top
// `limit` must still be exactly the head of the ranking that scores every
// result, and it must have scored fewer results than there are.
class WanderingFrames : public FrameSource {
public:
    struct Take {
        UpAxis up;
        std::vector<BoneFrame> frames;
    };
    WanderingFrames(std::mt19937& rng, int clips) {
        std::normal_distribution<double> g;
        // Takes start near one of a few poses, as a library holds many takes of one move.
        std::array<std::array<glm::dvec3, kBoneCount>, 4> poses;
        for (auto& pose : poses)
            for (auto& b : pose) b = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
        for (int c = 0; c < clips; ++c) {
            Take take{c % 3 == 2 ? UpAxis::z : UpAxis::y, {}};
            const glm::dvec3 up = take.up == UpAxis::y ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
            const glm::dvec3 side = take.up == UpAxis::y ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
            const glm::dvec3 ahead = glm::cross(side, up);
            std::array<glm::dvec3, kBoneCount> bones = poses[std::size_t(c) % poses.size()];
            for (auto& b : bones) b = glm::normalize(b + 0.3 * glm::dvec3(g(rng), g(rng), g(rng)));
            double heading = 0.3 * g(rng);
            const long n = 40 + static_cast<long>(rng() % 120);
            for (long f = 0; f < n; ++f) {
                BoneFrame frame{};
                for (int b = 0; b < kBoneCount; ++b) {
                    bones[b] = glm::normalize(bones[b] + 0.08 * glm::dvec3(g(rng), g(rng), g(rng)));
                    frame.bones[b] = glm::vec3(bones[b]);
                }
                heading += 0.02 * g(rng);
                frame.root_vector = glm::vec3(std::cos(heading) * ahead + std::sin(heading) * side);
                take.frames.push_back(frame);
            }
            takes_.push_back(std::move(take));
        }
    }
    const std::vector<Take>& takes() const { return takes_; }

    void frames(std::int64_t clip, long start, long end, std::vector<BoneFrame>& out) override {
        for (long f = start; f <= end; ++f) out.push_back(takes_.at(std::size_t(clip)).frames.at(std::size_t(f)));
    }
    double frame_time(std::int64_t) override { return 1.0 / 30.0; }
    UpAxis up_axis(std::int64_t clip) override { return takes_.at(std::size_t(clip)).up; }

private:
    std::vector<Take> takes_;
};

// A drawing of a frame: each bone projected on the frontal plane, turned by
// jitter and drawn at a length of its own.
Sketch drawing_of(const BoneFrame& frame, UpAxis up, double jitter_deg, std::mt19937& rng) {
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.5, 1.5);
    Sketch s;
    for (Role r : {Role::pelvis, Role::right_shoulder, Role::left_shoulder, Role::right_hip, Role::left_hip})
        s.joints[int(r)] = glm::dvec2(g(rng), g(rng));
    const FrontalPlane plane(frame.root_vector, up);
    for (int b = 0; b < kBoneCount; ++b) {  // every bone's first joint is placed before it
        const glm::dvec2 p = plane.project(frame.bones[b]);
        const double a = std::atan2(p.y, p.x) + jitter_deg * kPi / 180.0 * g(rng);
        s.joints[int(bone_to(Bone(b)))] = *s.joints[int(bone_from(Bone(b)))] + u(rng) * glm::dvec2(std::cos(a), std::sin(a));
    }
    return s;
}

// The segments of every take, keyed and given direction cells as an import does.
void index_takes(const WanderingFrames& frames, const IndexConfig& config, SegmentIndex& index) {
    for (std::size_t c = 0; c < frames.takes().size(); ++c) {
        const auto& take = frames.takes()[c];
        SegmentBuilder builder(1, [&](const Segment& s) {
            index.add(s.part, s.key, std::int64_t(c), s.start_frame, s.end_frame, s.directions.data());
        });
        for (const BoneFrame& f : take.frames) {
            const auto directions = frame_direction_cells(f, take.up);
            builder.add_frame(frame_keys(compute_angles(f, take.up), config), &directions);
        }
        builder.finish();
    }
    index.finish();
}

struct PruningCounts {
    long scored = 0, results = 0;  // over the searches with limits up to 10
    long partial_searches = 0;     // searches that reached a partial level
};

// Searches drawings of random frames with small limits: each answer must be
// the head of the answer that scores every result.
void expect_the_same_top(std::mt19937& rng, double jitter_deg, double tolerance_deg, PruningCounts& seen) {
    for (int database = 0; database < 6; ++database) {
        WanderingFrames frames(rng, 60);
        const IndexConfig config;
        SegmentIndex index;
        index_takes(frames, config, index);
        for (int q = 0; q < 15; ++q) {
            const auto& take = frames.takes()[rng() % frames.takes().size()];
            Sketch sketch = drawing_of(take.frames[rng() % take.frames.size()], take.up, jitter_deg, rng);
            if (q % 5 == 4) sketch.joints[int(Role::left_ankle)].reset();  // a leg left undrawn
            SearchOptions options;
            options.rank = RankMode::shape;
            options.tolerance_deg = tolerance_deg;
            options.limit = 100000;
            const auto everything = search(sketch, options, config, index, &frames);
            for (long limit : {1L, 3L, 10L, 40L}) {
                options.limit = limit;
                SearchCounts counts;
                const auto top = search(sketch, options, config, index, &frames, &counts);
                const std::string context = "database " + std::to_string(database) + " drawing " +
                                            std::to_string(q) + " limit " + std::to_string(limit);
                ASSERT_EQ(top.size(), std::min<std::size_t>(std::size_t(limit), everything.size())) << context;
                for (std::size_t i = 0; i < top.size(); ++i) {
                    EXPECT_EQ(top[i].clip_id, everything[i].clip_id) << context << " rank " << i + 1;
                    EXPECT_EQ(top[i].start_frame, everything[i].start_frame) << context << " rank " << i + 1;
                    EXPECT_EQ(top[i].end_frame, everything[i].end_frame) << context << " rank " << i + 1;
                    EXPECT_EQ(top[i].score, everything[i].score) << context << " rank " << i + 1;
                    EXPECT_EQ(top[i].best_frame, everything[i].best_frame) << context << " rank " << i + 1;
                    EXPECT_EQ(top[i].frequency, everything[i].frequency) << context << " rank " << i + 1;
                    EXPECT_EQ(top[i].parts, everything[i].parts) << context << " rank " << i + 1;
                }
                if (limit <= 10) {
                    seen.scored += counts.shape_scored;
                    seen.results += counts.full_matches + counts.partial_matches;
                    seen.partial_searches += counts.partial_matches > 0;
                }
            }
        }
    }
}

TEST(Search, ShapeRankingSkipsRunsItsBoundsRuleOutAndKeepsTheSameTop) {
    std::mt19937 rng(2024);
    PruningCounts seen;
    expect_the_same_top(rng, 10.0, 20.0, seen);
    // Bounds that never prune would score every result (limits up to 10 here).
    EXPECT_GT(seen.results, 3000);
    EXPECT_LT(seen.scored * 2, seen.results) << seen.scored << " scored of " << seen.results;
}

// Drawings far off their frame with no tolerance match few whole bodies, so
// the searches go down to partial levels, whose pieces are bounded by their
// runs' arcs and by the other parts' segments.
TEST(Search, ShapeRankingOfPartialLevelsSkipsPiecesAndKeepsTheSameTop) {
    std::mt19937 rng(77);
    PruningCounts seen;
    expect_the_same_top(rng, 30.0, 0.0, seen);
    EXPECT_GT(seen.partial_searches, 100);
    EXPECT_LT(seen.scored * 2, seen.results) << seen.scored << " scored of " << seen.results;
}

TEST(Search, ShapeRankingAndBestFrameMatchABruteForce) {
    std::mt19937 rng(77);
    for (int trial = 0; trial < 150; ++trial) {
        const Sketch sketch = random_sketch(rng);
        const IndexConfig config = random_config(rng);
        SearchOptions options;
        options.tolerance_deg = 10.0;
        options.limit = trial % 2 ? 100000 : 1 + rng() % 20;
        options.rank = trial % 3 ? RankMode::shape : RankMode::paper;
        const auto clips = random_clips(rng, sketch, config, options.tolerance_deg);
        MemorySegments segments(clips, 1);
        SyntheticFrames frames(clips);
        const auto want = brute_force(sketch, options, config, clips, 1, &frames);
        const auto got = search(sketch, options, config, segments, &frames);
        expect_same(got, want, sketch, true, "trial " + std::to_string(trial));
    }
}

// A clip_id filter is applied while the search selects: its rows are the
// unfiltered ranking's rows of those clips, `limit` of them, whichever
// ranking and levels, over an index of every segment and over the candidate
// segments alike.
TEST(Search, AllowedClipsGiveTheUnfilteredRankingsRowsOfThoseClips) {
    std::mt19937 rng(4242);
    long filtered_out = 0, partial = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const Sketch sketch = random_sketch(rng);
        const IndexConfig config = random_config(rng);
        SearchOptions options;
        options.tolerance_deg = 10.0;
        options.limit = trial % 2 ? 100000 : 1 + rng() % 10;
        options.rank = trial % 3 ? RankMode::shape : RankMode::paper;
        const auto clips = random_clips(rng, sketch, config, options.tolerance_deg);
        std::set<std::int64_t> chosen;
        std::vector<std::int64_t> ids;
        for (const Clip& c : clips)
            if (rng() % 2) {
                chosen.insert(c.id);
                ids.push_back(c.id);
                ids.push_back(c.id);  // repeats are allowed
            }
        ids.push_back(999999);  // a clip that does not exist
        const AllowedClips allowed = AllowedClips::only(ids);
        MemorySegments segments(clips, 1);
        SegmentIndex index;
        index_every_segment(clips, 1, index);
        SyntheticFrames frames(clips);
        const auto want = brute_force(sketch, options, config, clips, 1, &frames, &chosen);
        const std::string context = "trial " + std::to_string(trial);
        expect_same(search(sketch, options, config, segments, &frames, allowed), want, sketch, true, context);
        expect_same(search(sketch, options, config, index, &frames, nullptr, allowed), want, sketch, true,
                    context + " (index)");
        filtered_out += chosen.size() < clips.size();
        int drawn = 0;
        for (int p = 0; p < kPartCount; ++p) drawn += sketch.constrained(Part(p));
        for (const auto& w : want) partial += bits(w.parts) < drawn;
    }
    EXPECT_GT(filtered_out, 100);
    EXPECT_GT(partial, 200);
    // No clip allowed: no rows, not an error.
    const Sketch sketch = random_sketch(rng);
    const IndexConfig config;
    const auto clips = random_clips(rng, sketch, config, 10.0);
    SegmentIndex index;
    index_every_segment(clips, 1, index);
    EXPECT_TRUE(search(sketch, SearchOptions{}, config, index, nullptr, nullptr, AllowedClips::only({})).empty());
}

// Seen from another view (METHOD §7), the candidate keys are the view's and
// the shape ranking scores every match from the frames' unrounded vectors on
// the view's picture plane: the same rows as a brute force at views where
// that plane is spanned by body axes.
TEST(Search, ShapeRankingFromAnotherViewMatchesABruteForce) {
    std::mt19937 rng(9090);
    for (int trial = 0; trial < 120; ++trial) {
        const Sketch sketch = random_sketch(rng);
        const IndexConfig config = random_config(rng);
        SearchOptions options;
        options.rank = RankMode::shape;
        options.tolerance_deg = 10.0;
        const double views[] = {90.0, 180.0, -90.0};
        options.view_deg = views[trial % 3];
        options.limit = trial % 2 ? 100000 : 1 + rng() % 20;
        const auto clips = random_clips(rng, sketch, config, options.tolerance_deg);
        SegmentIndex index;
        index_every_segment(clips, 1, index);
        SyntheticFrames frames(clips);
        const auto want = brute_force(sketch, options, config, clips, 1, &frames);
        expect_same(search(sketch, options, config, index, &frames), want, sketch, true,
                    "trial " + std::to_string(trial) + " view " + std::to_string(options.view_deg));
    }
}

// Over a range of views each row's score is its best frame's best view, never
// worse than the centre view's, and the rows stay in score order per level.
TEST(Search, ARangeOfViewsScoresNoWorseThanItsCentre) {
    std::mt19937 rng(5150);
    long better = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const Sketch sketch = random_sketch(rng);
        const IndexConfig config = random_config(rng);
        SearchOptions options;
        options.rank = RankMode::shape;
        options.limit = 100000;
        options.view_deg = 90.0;
        const auto clips = random_clips(rng, sketch, config, options.tolerance_deg);
        SegmentIndex index;
        index_every_segment(clips, 1, index);
        SyntheticFrames frames(clips);
        const auto centre = search(sketch, options, config, index, &frames);
        options.view_tolerance_deg = 30.0;
        const auto range = search(sketch, options, config, index, &frames);
        // The range's candidate keys include the centre's: every centre row's frames come back.
        std::map<std::tuple<std::int64_t, long>, double> best_of_frame;
        for (const auto& r : range) {
            EXPECT_LE(r.start_frame, r.best_frame);
            EXPECT_GE(r.end_frame, r.best_frame);
            const ViewedDrawing centre_only(sketch, 90.0, 0.0);
            const UpAxis up = frames.up_axis(r.clip_id);
            EXPECT_LE(r.score, centre_only.fit(SyntheticFrames::frame(r.clip_id, r.best_frame, up), up).score + 1e-9);
        }
        for (std::size_t i = 1; i < range.size(); ++i)
            if (range[i].matched_parts == range[i - 1].matched_parts) EXPECT_LE(range[i - 1].score, range[i].score);
        if (!centre.empty() && !range.empty() && range.front().score < centre.front().score - 1e-9) ++better;
    }
    EXPECT_GT(better, 10);
}

TEST(Search, LooksUpEveryCandidateKeyOfEveryDrawnPartOnce) {
    const Sketch sketch = parse_sketch_json(
        R"({"right_shoulder": [0, 0], "right_elbow": [-1, -2], "right_wrist": [-2, -4],
            "pelvis": [0, -5], "neck": [0, 0], "head": [1, 2]})");
    std::vector<Clip> clips = {{1, {FrameKeys{}}, UpAxis::y}};
    MemorySegments segments(clips, 1);
    const IndexConfig config;
    search(sketch, SearchOptions{}, config, segments, nullptr);
    const long expected = long(candidate_keys(sketch, Part::right_arm, config, 10.0).size() +
                               candidate_keys(sketch, Part::torso, config, 10.0).size());
    EXPECT_EQ(segments.lookups, expected);
}

// A full match of arms and legs, hand-worked: the full match ranks first,
// then the partial pieces around it, never repeating its frames.
TEST(Search, HandWorkedFullAndPartialMatches) {
    const Sketch sketch = parse_sketch_json(
        R"({"right_shoulder": [0, 0], "right_elbow": [-1, -2], "right_wrist": [-2, -4],
            "left_shoulder": [2, 0], "left_elbow": [3, -2], "left_wrist": [4, -4]})");
    const PartKey right = pack_key({2, 1, 2, 1});  // a candidate of the drawn right arm
    const PartKey left = pack_key({0, 1, 1, 1});   // a candidate of the drawn left arm
    const PartKey other = pack_key({0, 0, 0, 0});  // an arm raised: no candidate
    Clip clip{5, {}, UpAxis::y};
    // frames 0-3: right only; 4-7: both; 8-9: neither; 10-11: left only
    for (int f = 0; f < 12; ++f) {
        FrameKeys k{};
        k[int(Part::right_arm)] = f < 8 ? right : other;
        k[int(Part::left_arm)] = (f >= 4 && f < 8) || f >= 10 ? left : other;
        clip.keys.push_back(k);
    }
    MemorySegments segments({clip}, 1);
    const auto results = search(sketch, SearchOptions{}, IndexConfig{}, segments, nullptr);
    ASSERT_EQ(results.size(), 3u);
    EXPECT_EQ(results[0].parts, "right_arm,left_arm");
    EXPECT_EQ(results[0].start_frame, 4);
    EXPECT_EQ(results[0].end_frame, 7);
    EXPECT_EQ(results[0].best_frame, 5);
    EXPECT_EQ(results[0].unconstrained, "right_leg,left_leg,torso");
    // Both partial pieces have frequency 1; the longer one comes first.
    EXPECT_EQ(results[1].parts, "right_arm");
    EXPECT_EQ(results[1].start_frame, 0);
    EXPECT_EQ(results[1].end_frame, 3);
    EXPECT_EQ(results[2].parts, "left_arm");
    EXPECT_EQ(results[2].start_frame, 10);
    EXPECT_EQ(results[2].end_frame, 11);

    // With limit 1 only the full match; with min_frames 3 the short piece goes.
    SearchOptions one;
    one.limit = 1;
    EXPECT_EQ(search(sketch, one, IndexConfig{}, segments, nullptr).size(), 1u);
    SearchOptions longer;
    longer.min_frames = 3;
    EXPECT_EQ(search(sketch, longer, IndexConfig{}, segments, nullptr).size(), 2u);
}

std::string search_error(const Sketch& sketch, const SearchOptions& options, const IndexConfig& config,
                         SegmentSource& segments, FrameSource* frames) {
    try {
        search(sketch, options, config, segments, frames);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Search, Errors) {
    const Sketch sketch = parse_sketch_json(R"({"pelvis": [0, 0], "neck": [0, 5], "head": [1, 6]})");
    std::vector<Clip> clips = {{1, {FrameKeys{}}, UpAxis::y}};
    MemorySegments segments(clips, 1);
    SearchOptions shape;
    shape.rank = RankMode::shape;
    EXPECT_NE(search_error(sketch, shape, IndexConfig{}, segments, nullptr).find("rank \"shape\" needs"),
              std::string::npos);
    SearchOptions bad;
    bad.limit = 0;
    EXPECT_NE(search_error(sketch, bad, IndexConfig{}, segments, nullptr).find("'limit'"), std::string::npos);
    bad = SearchOptions{};
    bad.min_frames = 0;
    EXPECT_NE(search_error(sketch, bad, IndexConfig{}, segments, nullptr).find("'min_frames'"), std::string::npos);
    bad = SearchOptions{};
    bad.tolerance_deg = 50;
    EXPECT_NE(search_error(sketch, bad, IndexConfig{}, segments, nullptr).find("'tolerance_deg'"),
              std::string::npos);
    EXPECT_NE(search_error(Sketch{}, SearchOptions{}, IndexConfig{}, segments, nullptr).find("nothing to match"),
              std::string::npos);

    IndexConfig fine;
    for (auto& part : fine.cells) part = {BoneCells{1.0, 1.0}, BoneCells{1.0, 1.0}};
    SearchOptions wide;
    wide.tolerance_deg = 45.0;
    const std::string m = search_error(sketch, wide, fine, segments, nullptr);
    EXPECT_NE(m.find("the drawn torso stands for"), std::string::npos) << m;
    EXPECT_NE(m.find("lower tolerance_deg"), std::string::npos) << m;
}

// A source whose segments of one part overlap, and frames that go missing.
class BrokenSegments : public SegmentSource {
public:
    void lookup(Part, PartKey key, std::vector<ClipInterval>& out) override {
        out.push_back({3, 0, 10, key, {}});
        out.push_back({3, 5, 12, key, {}});
    }
};

class MissingFrames : public FrameSource {
public:
    void frames(std::int64_t, long start, long, std::vector<BoneFrame>& out) override {
        out.push_back(SyntheticFrames::frame(1, start, UpAxis::y));
    }
    double frame_time(std::int64_t) override { return 0.01; }
    UpAxis up_axis(std::int64_t) override { return UpAxis::y; }
};

TEST(Search, InconsistentStorageIsReported) {
    const Sketch sketch = parse_sketch_json(R"({"pelvis": [0, 0], "neck": [0, 5], "head": [1, 6]})");
    BrokenSegments broken;
    EXPECT_THROW(search(sketch, SearchOptions{}, IndexConfig{}, broken, nullptr), std::runtime_error);

    Clip clip{1, {}, UpAxis::y};
    const PartKey k = candidate_keys(sketch, Part::torso, IndexConfig{}, 10.0).front();
    for (int f = 0; f < 4; ++f) {
        FrameKeys keys{};
        keys[int(Part::torso)] = k;
        clip.keys.push_back(keys);
    }
    MemorySegments segments({clip}, 1);
    MissingFrames missing;
    const std::string m = search_error(sketch, SearchOptions{}, IndexConfig{}, segments, &missing);
    EXPECT_NE(m.find("frame vectors of clip 1 frames 0..3 are missing"), std::string::npos) << m;
}

}  // namespace
}  // namespace posesketch
