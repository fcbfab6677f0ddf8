// The in-time join of a sequence search against hand-worked cases and
// against every chain enumerated (tests/support/sequence_brute_force.h), on
// random poses with many ties.
#include "query/sequence_join.h"

#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sequence_brute_force.h"

namespace posesketch {
namespace {

using search_testing::brute_force_sequences;

double thirty_fps(std::int64_t) { return 1.0 / 30.0; }

SequencePose pose(std::int64_t clip, long start, long end, long best, double score, int parts = 5) {
    return {clip, start, end, best, score, parts};
}

void expect_same(const std::vector<SequenceResult>& got, const std::vector<SequenceResult>& want,
                 const std::string& context) {
    ASSERT_EQ(got.size(), want.size()) << context;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const std::string at = context + " row " + std::to_string(i);
        EXPECT_EQ(got[i].rank, want[i].rank) << at;
        EXPECT_EQ(got[i].clip_id, want[i].clip_id) << at;
        EXPECT_EQ(got[i].start_frame, want[i].start_frame) << at;
        EXPECT_EQ(got[i].end_frame, want[i].end_frame) << at;
        EXPECT_EQ(got[i].frames, want[i].frames) << at;
        EXPECT_EQ(got[i].score, want[i].score) << at;
        EXPECT_EQ(got[i].matched_parts, want[i].matched_parts) << at;
        EXPECT_DOUBLE_EQ(got[i].duration_s, want[i].duration_s) << at;
    }
}

// Arms up at frames 10 and 100 of clip 1, arms down 15 frames (0.5 s) after
// the first and 45 frames (1.5 s) after the second; clip 2 has arms down only.
TEST(SequenceJoin, HandWorkedTwoDrawings) {
    const std::vector<std::vector<SequencePose>> poses = {
        {pose(1, 8, 12, 10, 4.0), pose(1, 98, 104, 100, 1.0), pose(2, 0, 3, 1, 0.5)},
        {pose(1, 20, 30, 25, 6.0), pose(1, 140, 150, 145, 2.0)},
    };
    const auto rows = join_sequences(poses, {0.0, 1.0}, 10, thirty_fps);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].rank, 1);
    EXPECT_EQ(rows[0].clip_id, 1);
    EXPECT_EQ(rows[0].start_frame, 8);
    EXPECT_EQ(rows[0].end_frame, 30);
    EXPECT_EQ(rows[0].frames, (std::vector<long>{10, 25}));
    EXPECT_DOUBLE_EQ(rows[0].score, 5.0);
    EXPECT_EQ(rows[0].matched_parts, 10);
    EXPECT_DOUBLE_EQ(rows[0].duration_s, 23.0 / 30.0);

    // Two seconds allowed: the second arms-up pose reaches its arms down and
    // ranks first (mean 1.5); the first keeps its own.
    const auto wider = join_sequences(poses, {0.0, 2.0}, 10, thirty_fps);
    ASSERT_EQ(wider.size(), 2u);
    EXPECT_EQ(wider[0].frames, (std::vector<long>{100, 145}));
    EXPECT_DOUBLE_EQ(wider[0].score, 1.5);
    EXPECT_EQ(wider[1].frames, (std::vector<long>{10, 25}));
    // At least a second apart: only the pair 1.5 s apart.
    const auto apart = join_sequences(poses, {1.0, 2.0}, 10, thirty_fps);
    ASSERT_EQ(apart.size(), 1u);
    EXPECT_EQ(apart[0].frames, (std::vector<long>{100, 145}));
    // The limit.
    EXPECT_EQ(join_sequences(poses, {0.0, 2.0}, 1, thirty_fps).size(), 1u);
}

// The order of drawings matters, the same frame never follows itself, and
// more matched parts outrank a better score.
TEST(SequenceJoin, OrderSameFrameAndMatchedParts) {
    // B before A in time: no sequence A then B.
    EXPECT_TRUE(join_sequences({{pose(1, 50, 60, 55, 1.0)}, {pose(1, 10, 20, 15, 1.0)}}, {0.0, 5.0}, 10, thirty_fps)
                    .empty());
    // The same best frame: not "then".
    EXPECT_TRUE(join_sequences({{pose(1, 10, 20, 15, 1.0)}, {pose(1, 10, 20, 15, 1.0)}}, {0.0, 5.0}, 10, thirty_fps)
                    .empty());
    // Clip 2's pair is closer in score, clip 1's matches more parts.
    const auto rows = join_sequences({{pose(1, 0, 1, 0, 9.0, 5), pose(2, 0, 1, 0, 1.0, 4)},
                                      {pose(1, 5, 6, 5, 9.0, 5), pose(2, 5, 6, 5, 1.0, 5)}},
                                     {0.0, 1.0}, 10, thirty_fps);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].clip_id, 1);
    EXPECT_EQ(rows[0].matched_parts, 10);
    EXPECT_EQ(rows[1].clip_id, 2);
    EXPECT_EQ(rows[1].matched_parts, 9);
}

// One occurrence per run: two first poses that both reach the same second
// pose give one sequence, the better one's.
TEST(SequenceJoin, APoseServesOneSequence) {
    const auto rows = join_sequences({{pose(1, 0, 4, 2, 3.0), pose(1, 5, 9, 7, 1.0)}, {pose(1, 20, 30, 25, 1.0)}},
                                     {0.0, 1.0}, 10, thirty_fps);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].frames, (std::vector<long>{7, 25}));
    EXPECT_EQ(rows[0].start_frame, 5);
}

TEST(SequenceJoin, FrameTimesPerClip) {
    // 60 frames apart: 0.5 s at 120 fps, 2 s at 30 fps.
    const auto time = [](std::int64_t clip) { return clip == 1 ? 1.0 / 120.0 : 1.0 / 30.0; };
    const auto rows = join_sequences({{pose(1, 0, 0, 0, 1.0), pose(2, 0, 0, 0, 1.0)},
                                      {pose(1, 60, 60, 60, 1.0), pose(2, 60, 60, 60, 1.0)}},
                                     {0.0, 1.0}, 10, time);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].clip_id, 1);
    EXPECT_DOUBLE_EQ(rows[0].duration_s, 61.0 / 120.0);
}

std::vector<std::vector<SequencePose>> random_poses(std::mt19937& rng, std::size_t drawings) {
    std::vector<std::vector<SequencePose>> poses(drawings);
    const int clips = 1 + static_cast<int>(rng() % 3);
    for (auto& mine : poses) {
        const int count = static_cast<int>(rng() % 13);
        std::set<std::pair<std::int64_t, long>> starts;  // each a distinct run
        for (int k = 0; k < count; ++k) {
            const std::int64_t clip = 1 + static_cast<std::int64_t>(rng() % clips);
            const long start = static_cast<long>(rng() % 90);
            if (!starts.insert({clip, start}).second) continue;
            const long end = start + static_cast<long>(rng() % 12);
            const long best = start + static_cast<long>(rng() % (end - start + 1));
            // Scores and parts from small sets, for ties.
            mine.push_back(pose(clip, start, end, best, 0.5 * static_cast<double>(rng() % 6), 3 + rng() % 3));
        }
    }
    return poses;
}

TEST(SequenceJoin, MatchesEveryChainEnumerated) {
    std::mt19937 rng(1616);
    const auto time = [](std::int64_t clip) { return clip == 2 ? 1.0 / 60.0 : 1.0 / 30.0; };
    long rows = 0, limited = 0, shared_dropped = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const std::size_t drawings = 1 + rng() % 4;
        const auto poses = random_poses(rng, drawings);
        const double min_s = (rng() % 3 == 0) ? 0.1 * static_cast<double>(rng() % 5) : 0.0;
        const SequenceGaps gaps{min_s, min_s + 0.2 * static_cast<double>(rng() % 8)};
        const long limit = rng() % 4 == 0 ? 1 + static_cast<long>(rng() % 3) : 1000;
        const auto want = brute_force_sequences(poses, gaps, limit, time);
        const auto got = join_sequences(poses, gaps, limit, time);
        expect_same(got, want, "trial " + std::to_string(trial));
        rows += static_cast<long>(got.size());
        limited += static_cast<long>(got.size()) == limit;
        // Two drawings: first poses with some second pose in reach, more than
        // the rows when a second pose would have served two sequences.
        if (limit == 1000 && drawings == 2) {
            long reaching = 0;
            for (const auto& p : poses[0]) {
                bool any = false;
                for (const auto& q : poses[1]) {
                    const double gap = static_cast<double>(q.best_frame - p.best_frame) * time(p.clip_id);
                    any = any || (q.clip_id == p.clip_id && q.best_frame > p.best_frame && gap >= gaps.min_s &&
                                  gap <= gaps.max_s);
                }
                reaching += any;
            }
            shared_dropped += reaching > static_cast<long>(got.size());
        }
    }
    EXPECT_GT(rows, 3000);
    EXPECT_GT(limited, 100);
    EXPECT_GT(shared_dropped, 100);
}

}  // namespace
}  // namespace posesketch
