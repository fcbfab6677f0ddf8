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

TEST(SearchPasses, OnlyMirrorAndDistinctNeedPasses) {
    SearchOptions options;
    EXPECT_FALSE(needs_passes(options));
    options.mirror = true;
    EXPECT_TRUE(needs_passes(options));
    options.mirror = false;
    options.distinct_s = 0.25;
    EXPECT_TRUE(needs_passes(options));
}

}  // namespace
}  // namespace posesketch
