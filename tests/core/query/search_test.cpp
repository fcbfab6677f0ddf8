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
#include "search_brute_force.h"

namespace posesketch {
namespace {

using namespace search_testing;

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
        const ViewedDrawing centre_only(sketch, 90.0, 0.0);
        for (const auto& r : range) {
            EXPECT_LE(r.start_frame, r.best_frame);
            EXPECT_GE(r.end_frame, r.best_frame);
            const UpAxis up = frames.up_axis(r.clip_id);
            EXPECT_LE(r.score, centre_only.fit(SyntheticFrames::frame(r.clip_id, r.best_frame, up), up).score + 1e-9);
        }
        for (std::size_t i = 1; i < range.size(); ++i)
            if (range[i].matched_parts == range[i - 1].matched_parts) {
                EXPECT_LE(range[i - 1].score, range[i].score);
            }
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
