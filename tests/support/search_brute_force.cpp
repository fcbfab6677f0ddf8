// The search's brute force and its random data (search_brute_force.h).
#include "search_brute_force.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include <glm/geometric.hpp>

#include "features/frontal_projection.h"
#include "query/candidates.h"

namespace posesketch::search_testing {

BoneFrame SyntheticFrames::frame(std::int64_t clip, long f, UpAxis up) {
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

MemorySegments::MemorySegments(const std::vector<Clip>& clips, long min_frames) {
    for (const Clip& clip : clips)  // in increasing clip order
        cut_segments(clip, min_frames, [&](const Segment& s) {
            by_key_[{s.part, s.key}].push_back({clip.id, s.start_frame, s.end_frame, s.key, s.directions});
        });
    for (auto& [k, v] : by_key_)
        std::sort(v.begin(), v.end(), [](const ClipInterval& a, const ClipInterval& b) {
            return std::tie(a.clip_id, a.start_frame) < std::tie(b.clip_id, b.start_frame);
        });
}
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
                                  const std::set<std::int64_t>* allowed) {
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

void index_every_segment(const std::vector<Clip>& clips, long min_frames, SegmentIndex& index) {
    for (const Clip& clip : clips)
        cut_segments(clip, min_frames, [&](const Segment& s) {
            index.add(s.part, s.key, clip.id, s.start_frame, s.end_frame, s.directions.data());
        });
    index.finish();
}

}  // namespace posesketch::search_testing
