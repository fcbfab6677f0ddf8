// The mirror and one-result-per-moment passes (query/search_passes.h) over a
// made-up plain search: each drawing's full ranked list is known, and a pass
// hands out its first `depth` rows, so the combined answer can be checked
// against filtering the whole lists by hand.
#include "query/search_passes.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "query/length_fit.h"
#include "query/result_order.h"

namespace posesketch {
namespace {

class FixedFrameTime : public FrameSource {
public:
    void frames(std::int64_t, long, long, std::vector<BoneFrame>&) override { std::abort(); }
    double frame_time(std::int64_t clip) override { return clip == 2 ? 1.0 / 60.0 : 1.0 / 30.0; }
    UpAxis up_axis(std::int64_t) override { return UpAxis::y; }
};

Sketch drawing_with_right_wrist_at(double x) {
    Sketch s;
    s.joints[int(Role::right_shoulder)] = glm::dvec2(0, 0);
    s.joints[int(Role::right_elbow)] = glm::dvec2(0, -1);
    s.joints[int(Role::right_wrist)] = glm::dvec2(x, -2);
    return s;
}

// A ranked list in shape order: scores increasing, few clips, best frames close together.
std::vector<SearchResult> ranked_list(std::mt19937& rng, int n, double first_score) {
    std::vector<SearchResult> list;
    double score = first_score;
    for (int i = 0; i < n; ++i) {
        SearchResult r;
        r.clip_id = 1 + rng() % 3;
        r.start_frame = rng() % 60;
        r.end_frame = r.start_frame + 5;
        r.best_frame = r.start_frame + rng() % 6;
        r.matched_parts = 1;
        score += 0.5 + (rng() % 4);
        r.score = score;
        list.push_back(r);
    }
    return list;
}

struct FakeSearch {
    std::vector<SearchResult> own, mirrored;
    std::vector<long> depths;
    SearchPass pass() {
        return [this](const Sketch& drawing, long depth) {
            depths.push_back(depth);
            // The mirror of a wrist drawn to the viewer's right is drawn to the left (and on the other arm).
            const bool is_mirror = !drawing.joints[int(Role::right_wrist)];
            const auto& list = is_mirror ? mirrored : own;
            return std::vector<SearchResult>(list.begin(), list.begin() + std::min<long>(depth, long(list.size())));
        };
    }
};

// The answer written out: merge the whole lists, then keep each row whose
// best frame is at least the window away from every kept row's in its clip.
std::vector<SearchResult> by_hand(std::vector<SearchResult> own, std::vector<SearchResult> mirrored, bool mirror,
                                  double distinct_s, long limit) {
    std::vector<SearchResult> all = own;
    if (mirror)
        for (auto r : mirrored) {
            r.mirrored = true;
            all.push_back(r);
        }
    std::stable_sort(all.begin(), all.end(),
                     [](const SearchResult& a, const SearchResult& b) { return ranks_before(a, b, RankMode::shape); });
    std::vector<SearchResult> out;
    for (const auto& r : all) {
        if (long(out.size()) == limit) break;
        const double frame_time = r.clip_id == 2 ? 1.0 / 60.0 : 1.0 / 30.0;
        bool near = false;
        for (const auto& k : out)
            near |= k.clip_id == r.clip_id && std::abs(k.best_frame - r.best_frame) * frame_time < distinct_s - 1e-9;
        if (!near || distinct_s == 0.0) out.push_back(r);
    }
    return out;
}

TEST(SearchPasses, MirrorAndDistinctMatchFilteringTheWholeListsByHand) {
    std::mt19937 rng(11);
    FixedFrameTime frames;
    long deepened = 0;
    for (int trial = 0; trial < 300; ++trial) {
        FakeSearch fake;
        fake.own = ranked_list(rng, 1 + rng() % 400, 0.0);
        fake.mirrored = ranked_list(rng, 1 + rng() % 400, 0.25);
        SearchOptions options;
        options.rank = RankMode::shape;
        options.limit = 1 + rng() % 60;
        options.mirror = rng() % 2;
        options.distinct_s = rng() % 3 ? 0.2 : 0.0;  // 6 frames at 30 fps, 12 at 60 fps
        if (!needs_passes(options)) continue;
        const auto got = combined_passes(drawing_with_right_wrist_at(1.0), options, &frames, fake.pass());
        const auto want = by_hand(fake.own, fake.mirrored, options.mirror, options.distinct_s, options.limit);
        const std::string context = "trial " + std::to_string(trial) + " limit " + std::to_string(options.limit) + " mirror " + std::to_string(options.mirror) + " distinct " + std::to_string(options.distinct_s) + " sizes " + std::to_string(fake.own.size()) + "/" + std::to_string(fake.mirrored.size());
        ASSERT_EQ(got.size(), want.size()) << context;
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].rank, long(i) + 1) << context;
            EXPECT_EQ(got[i].clip_id, want[i].clip_id) << context;
            EXPECT_EQ(got[i].start_frame, want[i].start_frame) << context;
            EXPECT_EQ(got[i].best_frame, want[i].best_frame) << context;
            EXPECT_EQ(got[i].mirrored, want[i].mirrored) << context;
        }
        deepened += fake.depths.size() > (options.mirror ? 2u : 1u);
    }
    // Lists with many repeats must have needed deeper passes.
    EXPECT_GT(deepened, 20);
}

// Frames made up per (clip, frame), the same on every call.
class MadeUpFrames : public FrameSource {
public:
    static BoneFrame frame(std::int64_t clip, long f) {
        std::mt19937 rng(static_cast<unsigned>(clip * 7919 + f));
        std::normal_distribution<float> g;
        BoneFrame bf{};
        for (auto& b : bf.bones) b = glm::vec3(g(rng), g(rng), g(rng));
        bf.root_vector = glm::normalize(glm::vec3(g(rng), 0.0f, g(rng)));
        return bf;
    }
    void frames(std::int64_t clip, long start, long end, std::vector<BoneFrame>& out) override {
        for (long f = start; f <= end; ++f) out.push_back(frame(clip, f));
    }
    double frame_time(std::int64_t) override { return 1.0 / 30.0; }
    UpAxis up_axis(std::int64_t) override { return UpAxis::y; }
};

// With a length weight each row's score adds the weight times its best
// frame's length mismatch (of the mirror's drawing for a mirrored row), and
// the rows are ranked again by it, more matched parts first.
TEST(SearchPasses, LengthWeightAddsTheBestFramesMismatchAndRanksAgain) {
    std::mt19937 rng(23);
    MadeUpFrames frames;
    Sketch drawing = drawing_with_right_wrist_at(1.0);
    drawing.joints[int(Role::left_shoulder)] = glm::dvec2(1, 0);
    drawing.joints[int(Role::left_elbow)] = glm::dvec2(2, -0.3);
    long reordered = 0;
    for (int trial = 0; trial < 100; ++trial) {
        FakeSearch fake;
        fake.own = ranked_list(rng, 1 + rng() % 40, 0.0);
        fake.mirrored = ranked_list(rng, 1 + rng() % 40, 0.25);
        for (auto* list : {&fake.own, &fake.mirrored})
            for (auto& r : *list) r.matched_parts = 1 + rng() % 2;
        for (auto* list : {&fake.own, &fake.mirrored})
            std::stable_sort(list->begin(), list->end(), [](const SearchResult& a, const SearchResult& b) {
                return ranks_before(a, b, RankMode::shape);
            });
        SearchOptions options;
        options.rank = RankMode::shape;
        options.limit = 1 + rng() % 10;  // the lists (at most 40) lie within the depth searched
        options.mirror = trial % 2;
        options.length_weight_deg = 20.0;
        const auto got = combined_passes(drawing, options, &frames, fake.pass());
        // By hand: every row rescored, then the order of the rows.
        std::vector<SearchResult> all = fake.own;
        const Sketch mirror = mirror_sketch(drawing);
        if (options.mirror)
            for (auto r : fake.mirrored) {
                r.mirrored = true;
                all.push_back(r);
            }
        const auto angle_order = [](std::vector<SearchResult> v) {
            std::stable_sort(v.begin(), v.end(), [](const SearchResult& a, const SearchResult& b) {
                return ranks_before(a, b, RankMode::shape);
            });
            return v;
        };
        all = angle_order(all);
        const std::vector<SearchResult> by_angle = all;
        for (auto& r : all)
            r.score += 20.0 * length_mismatch(r.mirrored ? mirror : drawing, MadeUpFrames::frame(r.clip_id, r.best_frame),
                                              UpAxis::y, 0.0);
        all = angle_order(all);
        ASSERT_EQ(got.size(), std::min<std::size_t>(options.limit, all.size()));
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].clip_id, all[i].clip_id) << trial;
            EXPECT_EQ(got[i].start_frame, all[i].start_frame) << trial;
            EXPECT_NEAR(got[i].score, all[i].score, 1e-9) << trial;
            if (i) {
                EXPECT_LE(got[i].matched_parts, got[i - 1].matched_parts) << trial;
            }
        }
        reordered += !got.empty() && (got[0].clip_id != by_angle[0].clip_id || got[0].start_frame != by_angle[0].start_frame);
    }
    EXPECT_GT(reordered, 10);
}

TEST(SearchPasses, OnlyMirrorDistinctAndLengthsNeedPasses) {
    SearchOptions options;
    EXPECT_FALSE(needs_passes(options));
    options.mirror = true;
    EXPECT_TRUE(needs_passes(options));
    options.mirror = false;
    options.distinct_s = 0.25;
    EXPECT_TRUE(needs_passes(options));
    options.distinct_s = 0.0;
    options.length_weight_deg = 20.0;
    EXPECT_TRUE(needs_passes(options));
}

}  // namespace
}  // namespace posesketch
