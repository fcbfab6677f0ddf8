// CombinationIndex: the runs of every part set against a frame-by-frame scan
// of random keys, the order of each combination's runs, matching() against a
// filter over every combination, and a hand-worked case.
#include "index/combination_index.h"

#include <algorithm>
#include <map>
#include <random>
#include <memory>
#include <set>
#include <thread>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "features/segments.h"
#include "index/segment_index.h"
#include "random_index.h"

namespace posesketch {
namespace {

using Keys = std::array<PartKey, kPartCount>;

struct Clip {
    std::int64_t id;
    std::vector<Keys> keys;
    std::vector<std::array<bool, kPartCount>> indexed;  // the frame's run is kept in segments
};

struct KeyRun {
    std::int64_t clip;
    long start, end;
    Keys keys;
    bool operator<(const KeyRun& o) const {
        return std::tie(clip, start, end, keys) < std::tie(o.clip, o.start, o.end, o.keys);
    }
    bool operator==(const KeyRun& o) const { return !(*this < o) && !(o < *this); }
};

// Keys from a small alphabet that stay put for a while; runs shorter than
// min_frames leave no segment (as the index's minimum duration does).
std::vector<Clip> random_clips(std::mt19937& rng, SegmentIndex& index, long min_frames) {
    std::vector<Clip> clips;
    std::int64_t id = 1 + rng() % 4;
    const int count = 1 + rng() % 6;
    for (int c = 0; c < count; ++c, id += 1 + rng() % 3) {
        Clip clip{id, {}, {}};
        const long frames = 1 + rng() % 120;
        Keys k{};
        for (long f = 0; f < frames; ++f) {
            for (int p = 0; p < kPartCount; ++p)
                if (f == 0 || rng() % 5 == 0) k[p] = 1 + rng() % 3;
            clip.keys.push_back(k);
        }
        clip.indexed.resize(frames);
        for (int p = 0; p < kPartCount; ++p)
            for (long f = 0; f < frames;) {
                long g = f;
                while (g < frames && clip.keys[g][p] == clip.keys[f][p]) ++g;
                for (long h = f; h < g; ++h) clip.indexed[h][p] = g - f >= min_frames;
                f = g;
            }
        SegmentBuilder builder(min_frames, [&](const Segment& s) {
            index.add(s.part, s.key, clip.id, s.start_frame, s.end_frame);
        });
        for (const auto& keys : clip.keys) builder.add_frame(keys);
        builder.finish();
        clips.push_back(std::move(clip));
    }
    index.finish();
    return clips;
}

std::vector<KeyRun> brute_runs(const std::vector<Clip>& clips, PartMask mask) {
    std::vector<KeyRun> runs;
    for (const Clip& clip : clips) {
        const long n = static_cast<long>(clip.keys.size());
        for (long f = 0; f < n;) {
            bool all = true;
            for (int p = 0; p < kPartCount; ++p)
                if ((mask >> p & 1) && !clip.indexed[f][p]) all = false;
            if (!all) {
                ++f;
                continue;
            }
            Keys keys{};
            for (int p = 0; p < kPartCount; ++p)
                if (mask >> p & 1) keys[p] = clip.keys[f][p];
            long g = f + 1;
            for (; g < n; ++g) {
                bool same = true;
                for (int p = 0; p < kPartCount; ++p)
                    if ((mask >> p & 1) && (!clip.indexed[g][p] || clip.keys[g][p] != keys[p])) same = false;
                if (!same) break;
            }
            runs.push_back({clip.id, f, g - 1, keys});
            f = g;
        }
    }
    std::sort(runs.begin(), runs.end());
    return runs;
}

TEST(CombinationIndex, RunsOfEveryPartSetMatchAFrameByFrameScan) {
    std::mt19937 rng(515);
    const std::vector<PartKey> every_key = {1, 2, 3};
    long runs_seen = 0;
    for (int trial = 0; trial < 200; ++trial) {
        SegmentIndex index;
        const long min_frames = trial % 3 == 0 ? 1 + rng() % 3 : 1;
        const auto clips = random_clips(rng, index, min_frames);
        for (PartMask mask = 1; mask < 32; ++mask) {
            const CombinationIndex& combos = index.combinations(mask);
            EXPECT_EQ(&combos, &index.combinations(mask)) << "built once";
            EXPECT_EQ(combos.parts(), mask);
            std::array<const std::vector<PartKey>*, kPartCount> all{};
            for (int p = 0; p < kPartCount; ++p)
                if (mask >> p & 1) all[p] = &every_key;
            std::vector<const Combination*> found;
            combos.matching(all, found);
            ASSERT_EQ(found.size(), combos.combination_count());
            std::vector<KeyRun> got;
            for (const Combination* c : found) {
                for (int p = 0; p < kPartCount; ++p)
                    if (!(mask >> p & 1)) {
                        EXPECT_EQ(c->keys[p], 0);
                    }
                const CombinationRun* prev = nullptr;
                for (auto* r = combos.runs_begin(*c); r != combos.runs_end(*c); ++r) {
                    got.push_back({index.clip_id(r->clip), r->start_frame, r->end_frame, c->keys});
                    if (prev) {  // longest first, then earlier in the database
                        EXPECT_TRUE(std::make_tuple(-prev->frame_count(), prev->clip, prev->start_frame) <
                                    std::make_tuple(-r->frame_count(), r->clip, r->start_frame));
                    }
                    prev = r;
                }
                for (long m : {1L, 2L, 5L}) {
                    std::size_t n = 0;
                    for (auto* r = combos.runs_begin(*c); r != combos.runs_end(*c); ++r) n += r->frame_count() >= m;
                    EXPECT_EQ(combos.runs_at_least(*c, m), n);
                }
            }
            std::sort(got.begin(), got.end());
            const auto want = brute_runs(clips, mask);
            ASSERT_EQ(got, want) << "trial " << trial << " mask " << mask;
            EXPECT_EQ(combos.run_count(), want.size());
            runs_seen += static_cast<long>(want.size());
        }
    }
    EXPECT_GT(runs_seen, 50000);
}

TEST(CombinationIndex, MatchingFindsExactlyTheCombinationsOfCandidateKeys) {
    std::mt19937 rng(99);
    for (int trial = 0; trial < 100; ++trial) {
        SegmentIndex index;
        random_clips(rng, index, 1);
        const PartMask mask = 1 + rng() % 31;
        std::array<std::vector<PartKey>, kPartCount> keys;
        std::array<const std::vector<PartKey>*, kPartCount> candidates{}, all{};
        const std::vector<PartKey> every_key = {1, 2, 3};
        for (int p = 0; p < kPartCount; ++p) {
            if (!(mask >> p & 1)) continue;
            for (PartKey k = 1; k <= 4; ++k)  // 4 never occurs
                if (rng() % 2) keys[p].push_back(k);
            candidates[p] = &keys[p];
            all[p] = &every_key;
        }
        const CombinationIndex& combos = index.combinations(mask);
        std::vector<const Combination*> every, found;
        combos.matching(all, every);
        combos.matching(candidates, found);
        std::vector<const Combination*> want;
        for (const Combination* c : every) {
            bool ok = true;
            for (int p = 0; p < kPartCount; ++p)
                if (mask >> p & 1) ok = ok && std::binary_search(keys[p].begin(), keys[p].end(), c->keys[p]);
            if (ok) want.push_back(c);
        }
        EXPECT_EQ(found, want) << "trial " << trial;
    }
}

// What a combination's arcs must be: per run and bone of the set, the arc of
// its frames' cells, a whole circle in a clip without directions.
void expect_arcs_of_cells(const SegmentIndex& index, const CombinationIndex& combos, const Combination& c,
                          PartMask mask) {
    for (int p = 0; p < kPartCount; ++p) {
        if (!(mask >> p & 1)) continue;
        for (Bone bone : part_bones(Part(p))) {
            const int b = static_cast<int>(bone);
            ASSERT_TRUE(combos.has_arcs(b));
            const std::uint8_t* starts = combos.arc_starts(c, b);
            const std::uint8_t* extents = combos.arc_extents(c, b);
            for (std::uint32_t i = 0; i < c.run_count; ++i) {
                const CombinationRun& run = combos.runs_begin(c)[i];
                const AngleArc want = index.has_directions(run.clip)
                                          ? arc_of_cells(index.directions(run.clip, run.start_frame) + b,
                                                         static_cast<std::size_t>(run.frame_count()), kBoneCount)
                                          : AngleArc{};
                ASSERT_EQ((AngleArc{starts[i], extents[i]}), want)
                    << "mask " << mask << " run " << i << " of " << c.run_count << " bone " << b;
            }
        }
    }
}

// The arcs are computed on first use, block by block: whatever the order the
// combinations are first read in, each run's are its cells' arcs, and the
// padding after the last run reads as zeros.
TEST(CombinationIndex, ArcsAreTheArcsOfEachRunsCellsInAnyOrderOfFirstUse) {
    std::mt19937 rng(4242);
    long runs = 0, whole = 0;
    for (int trial = 0; trial < 12; ++trial) {
        const auto index = testing::random_index_with_directions(rng, 20 + trial * 15, 150);
        for (std::uint32_t c = 0; c < index->clip_count(); ++c) whole += !index->has_directions(c);
        for (PartMask mask = 1; mask < 32; ++mask) {
            const CombinationIndex& combos = index->combinations(mask);
            std::array<const std::vector<PartKey>*, kPartCount> all{};
            const std::vector<PartKey> every_key = {1, 2, 3};
            for (int p = 0; p < kPartCount; ++p)
                if (mask >> p & 1) all[p] = &every_key;
            std::vector<const Combination*> found;
            combos.matching(all, found);
            ASSERT_EQ(found.size(), combos.combination_count());
            if (trial % 2) std::reverse(found.begin(), found.end());
            else std::shuffle(found.begin(), found.end(), rng);
            for (const Combination* c : found) expect_arcs_of_cells(*index, combos, *c, mask);
            // The last run's block is padded with zeros.
            const Combination* last = *std::max_element(found.begin(), found.end(), [](auto* a, auto* b) {
                return a->first_run < b->first_run;
            });
            const int bone = static_cast<int>(part_bones(Part(__builtin_ctz(mask)))[0]);
            for (std::size_t i = last->run_count; i < last->run_count + kRunBlock; ++i) {
                EXPECT_EQ(combos.arc_starts(*last, bone)[i], 0);
                EXPECT_EQ(combos.arc_extents(*last, bone)[i], 0);
            }
            runs += static_cast<long>(combos.run_count());
        }
    }
    EXPECT_GT(runs, 20000);
    EXPECT_GT(whole, 20);
}

// Searches on several threads share one index: threads reading the arcs of
// the same combinations first, at once, each see every run's arcs.
TEST(CombinationIndex, ArcsFirstReadOnSeveralThreadsAtOnce) {
    std::mt19937 rng(77);
    const auto index = testing::random_index_with_directions(rng, 300, 150);
    const PartMask mask = 0b11111;
    const CombinationIndex& combos = index->combinations(mask);
    std::array<const std::vector<PartKey>*, kPartCount> all{};
    const std::vector<PartKey> every_key = {1, 2, 3};
    for (int p = 0; p < kPartCount; ++p) all[p] = &every_key;
    std::vector<const Combination*> found;
    combos.matching(all, found);
    ASSERT_GT(combos.run_count(), 2000u);
    // Per thread, per combination (in the order of found), its bones' arcs.
    std::vector<std::vector<std::vector<std::uint8_t>>> seen(4, std::vector<std::vector<std::uint8_t>>(found.size()));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (std::size_t k = 0; k < found.size(); ++k) {
                const std::size_t n = t % 2 ? found.size() - 1 - k : k;  // two threads from each end
                const Combination& c = *found[n];
                for (int b = 0; b < kBoneCount; ++b) {
                    const std::uint8_t* starts = combos.arc_starts(c, b);
                    const std::uint8_t* extents = combos.arc_extents(c, b);
                    seen[t][n].insert(seen[t][n].end(), starts, starts + c.run_count);
                    seen[t][n].insert(seen[t][n].end(), extents, extents + c.run_count);
                }
            }
        });
    for (auto& t : threads) t.join();
    for (const Combination* c : found) expect_arcs_of_cells(*index, combos, *c, mask);
    for (int t = 1; t < 4; ++t) EXPECT_EQ(seen[t], seen[0]) << "thread " << t;
}

TEST(CombinationIndex, HandWorkedArms) {
    SegmentIndex index;
    // Clip 5: right arm key 10 on 0-9, 11 on 10-19; left arm 20 on 0-4, 21 on 5-19.
    index.add(Part::right_arm, 10, 5, 0, 9);
    index.add(Part::right_arm, 11, 5, 10, 19);
    index.add(Part::left_arm, 20, 5, 0, 4);
    index.add(Part::left_arm, 21, 5, 5, 19);
    // Clip 6: right arm 10 on 0-29, left arm 21 on 3-29 (0-2 too short to be kept).
    index.add(Part::right_arm, 10, 6, 0, 29);
    index.add(Part::left_arm, 21, 6, 3, 29);
    index.finish();
    const CombinationIndex& arms = index.combinations((1u << int(Part::right_arm)) | (1u << int(Part::left_arm)));
    ASSERT_EQ(arms.combination_count(), 3u);
    const std::vector<PartKey> right = {10}, left = {21};
    std::array<const std::vector<PartKey>*, kPartCount> candidates{};
    candidates[int(Part::right_arm)] = &right;
    candidates[int(Part::left_arm)] = &left;
    std::vector<const Combination*> found;
    arms.matching(candidates, found);
    ASSERT_EQ(found.size(), 1u);
    // (10, 21): clip 6 frames 3-29 (27 frames), then clip 5 frames 5-9.
    ASSERT_EQ(found[0]->run_count, 2u);
    const CombinationRun* r = arms.runs_begin(*found[0]);
    EXPECT_EQ(index.clip_id(r[0].clip), 6);
    EXPECT_EQ(r[0].start_frame, 3);
    EXPECT_EQ(r[0].end_frame, 29);
    EXPECT_EQ(index.clip_id(r[1].clip), 5);
    EXPECT_EQ(r[1].start_frame, 5);
    EXPECT_EQ(r[1].end_frame, 9);
    EXPECT_EQ(arms.runs_at_least(*found[0], 6), 1u);
    EXPECT_EQ(arms.runs_at_least(*found[0], 5), 2u);

    std::array<const std::vector<PartKey>*, kPartCount> missing{};
    missing[int(Part::right_arm)] = &right;
    EXPECT_THROW(arms.matching(missing, found), std::invalid_argument);
}

}  // namespace
}  // namespace posesketch
