// Segments (METHOD §3): maximal runs of one key per part, streamed frame by
// frame, and the minimum-duration filter.
#include "features/segments.h"

#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

using FrameKeys = std::array<PartKey, kPartCount>;

std::vector<Segment> build(const std::vector<FrameKeys>& frames, long min_frames) {
    std::vector<Segment> out;
    SegmentBuilder builder(min_frames, [&](const Segment& s) { out.push_back(s); });
    for (const auto& f : frames) builder.add_frame(f);
    builder.finish();
    return out;
}

std::vector<Segment> of_part(const std::vector<Segment>& all, Part part) {
    std::vector<Segment> out;
    for (const auto& s : all)
        if (s.part == part) out.push_back(s);
    return out;
}

// Frames whose every part has the given key sequence, e.g. {7, 7, 3}.
std::vector<FrameKeys> uniform_frames(const std::vector<PartKey>& keys) {
    std::vector<FrameKeys> frames;
    for (PartKey k : keys) {
        FrameKeys f;
        f.fill(k);
        frames.push_back(f);
    }
    return frames;
}

TEST(SegmentBuilder, AnEmptyStreamEmitsNothing) {
    EXPECT_TRUE(build({}, 1).empty());
    EXPECT_TRUE(build({}, 5).empty());
}

TEST(SegmentBuilder, HandWorkedRuns) {
    // Keys 5 5 5 9 9 5 -> [0,2] key 5, [3,4] key 9, [5,5] key 5 (a key that
    // comes back starts a new segment).
    auto all = build(uniform_frames({5, 5, 5, 9, 9, 5}), 1);
    for (int p = 0; p < kPartCount; ++p) {
        auto s = of_part(all, static_cast<Part>(p));
        ASSERT_EQ(s.size(), 3u);
        EXPECT_EQ(s[0].key, 5);
        EXPECT_EQ(s[0].start_frame, 0);
        EXPECT_EQ(s[0].end_frame, 2);
        EXPECT_EQ(s[1].key, 9);
        EXPECT_EQ(s[1].start_frame, 3);
        EXPECT_EQ(s[1].end_frame, 4);
        EXPECT_EQ(s[2].key, 5);
        EXPECT_EQ(s[2].start_frame, 5);
        EXPECT_EQ(s[2].end_frame, 5);
    }
}

TEST(SegmentBuilder, PartsAreIndependent) {
    // Only the torso changes, at frame 2: every other part is one segment.
    std::vector<FrameKeys> frames(4, FrameKeys{1, 2, 3, 4, 5});
    frames[2][4] = frames[3][4] = 6;
    auto all = build(frames, 1);
    for (int p = 0; p < 4; ++p) {
        auto s = of_part(all, static_cast<Part>(p));
        ASSERT_EQ(s.size(), 1u) << p;
        EXPECT_EQ(s[0].key, p + 1);
        EXPECT_EQ(s[0].start_frame, 0);
        EXPECT_EQ(s[0].end_frame, 3);
    }
    auto torso = of_part(all, Part::torso);
    ASSERT_EQ(torso.size(), 2u);
    EXPECT_EQ(torso[0].end_frame, 1);
    EXPECT_EQ(torso[1].start_frame, 2);
    EXPECT_EQ(torso[1].key, 6);
}

TEST(SegmentBuilder, FinishEmitsTheOpenRunsAndOnlyOnce) {
    std::vector<Segment> out;
    SegmentBuilder builder(1, [&](const Segment& s) { out.push_back(s); });
    builder.add_frame(FrameKeys{1, 1, 1, 1, 1});
    builder.add_frame(FrameKeys{1, 1, 1, 1, 1});
    EXPECT_TRUE(out.empty()) << "a run still open must not be emitted before finish()";
    builder.finish();
    ASSERT_EQ(out.size(), 5u);
    for (int p = 0; p < kPartCount; ++p) {
        EXPECT_EQ(out[p].part, static_cast<Part>(p));
        EXPECT_EQ(out[p].start_frame, 0);
        EXPECT_EQ(out[p].end_frame, 1);
    }
    builder.finish();
    EXPECT_EQ(out.size(), 5u);
}

TEST(SegmentBuilder, ASegmentIsEmittedAsSoonAsItsRunEnds) {
    std::vector<Segment> out;
    SegmentBuilder builder(1, [&](const Segment& s) { out.push_back(s); });
    builder.add_frame(FrameKeys{1, 1, 1, 1, 1});
    builder.add_frame(FrameKeys{2, 1, 1, 1, 1});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].part, Part::right_arm);
    EXPECT_EQ(out[0].key, 1);
    EXPECT_EQ(out[0].end_frame, 0);
}

TEST(SegmentBuilder, RunsShorterThanTheMinimumAreDropped) {
    // Keys 1 1 1 2 3 3 with min 2 -> [0,2] key 1 and [4,5] key 3; the single
    // frame of key 2 is dropped (the others are not stretched over it).
    auto all = of_part(build(uniform_frames({1, 1, 1, 2, 3, 3}), 2), Part::left_leg);
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].key, 1);
    EXPECT_EQ(all[0].end_frame, 2);
    EXPECT_EQ(all[1].key, 3);
    EXPECT_EQ(all[1].start_frame, 4);
    EXPECT_EQ(all[1].end_frame, 5);
    // min 3 keeps only the first; the open run at the end is filtered too.
    auto three = of_part(build(uniform_frames({1, 1, 1, 2, 3, 3}), 3), Part::left_leg);
    ASSERT_EQ(three.size(), 1u);
    EXPECT_EQ(three[0].key, 1);
    // Nothing survives a minimum longer than the clip.
    EXPECT_TRUE(build(uniform_frames({1, 1, 1}), 4).empty());
    // 0 and negative minimums keep everything, like 1.
    EXPECT_EQ(build(uniform_frames({1, 2, 3}), 0).size(), 15u);
    EXPECT_EQ(build(uniform_frames({1, 2, 3}), -4).size(), 15u);
}

TEST(SegmentBuilder, TilesRandomKeyStreamsExactly) {
    std::mt19937 rng(99);
    for (int trial = 0; trial < 300; ++trial) {
        int frame_count = std::uniform_int_distribution<int>(1, 400)(rng);
        // Few distinct keys and sticky runs, like real motion.
        int distinct = std::uniform_int_distribution<int>(1, 4)(rng);
        double change = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        std::vector<FrameKeys> frames(frame_count);
        FrameKeys current{};
        for (auto& f : frames) {
            for (int p = 0; p < kPartCount; ++p)
                if (std::bernoulli_distribution(change)(rng))
                    current[p] = pack_key({std::uniform_int_distribution<int>(0, distinct - 1)(rng), p % 2, 0, 1});
            f = current;
        }
        auto all = build(frames, 1);
        for (int p = 0; p < kPartCount; ++p) {
            auto segs = of_part(all, static_cast<Part>(p));
            ASSERT_FALSE(segs.empty());
            long next = 0;
            for (std::size_t i = 0; i < segs.size(); ++i) {
                const Segment& s = segs[i];
                ASSERT_EQ(s.start_frame, next) << "segments must tile the frames, trial " << trial;
                ASSERT_LE(s.start_frame, s.end_frame);
                for (long f = s.start_frame; f <= s.end_frame; ++f)
                    ASSERT_EQ(frames[f][p], s.key) << "frame " << f << " trial " << trial;
                if (i > 0) {
                    ASSERT_NE(segs[i - 1].key, s.key) << "neighbours must differ (maximal runs)";
                }
                next = s.end_frame + 1;
            }
            ASSERT_EQ(next, frame_count);
        }

        // With a minimum: exactly the runs of at least that many frames remain.
        long min_frames = std::uniform_int_distribution<long>(2, 12)(rng);
        auto filtered = build(frames, min_frames);
        std::vector<Segment> expected;
        for (const auto& s : all)
            if (s.end_frame - s.start_frame + 1 >= min_frames) expected.push_back(s);
        ASSERT_EQ(filtered.size(), expected.size());
        for (int p = 0; p < kPartCount; ++p) {
            auto got = of_part(filtered, static_cast<Part>(p));
            auto want = of_part(expected, static_cast<Part>(p));
            ASSERT_EQ(got.size(), want.size());
            for (std::size_t i = 0; i < got.size(); ++i) {
                EXPECT_EQ(got[i].key, want[i].key);
                EXPECT_EQ(got[i].start_frame, want[i].start_frame);
                EXPECT_EQ(got[i].end_frame, want[i].end_frame);
            }
        }
    }
}

TEST(SegmentBuilder, CanBeReusedForTheNextClipAfterFinish) {
    std::vector<Segment> out;
    SegmentBuilder builder(1, [&](const Segment& s) { out.push_back(s); });
    builder.add_frame(FrameKeys{1, 1, 1, 1, 1});
    builder.finish();
    out.clear();
    builder.add_frame(FrameKeys{2, 2, 2, 2, 2});
    builder.add_frame(FrameKeys{2, 2, 2, 2, 2});
    builder.finish();
    ASSERT_EQ(out.size(), 5u);
    EXPECT_EQ(out[0].key, 2);
    EXPECT_EQ(out[0].start_frame, 0);
    EXPECT_EQ(out[0].end_frame, 1);
}

TEST(MinSegmentFrames, SmallestFrameCountLastingTheDuration) {
    EXPECT_EQ(min_segment_frames(0.0, 1.0 / 30), 1);
    EXPECT_EQ(min_segment_frames(0.1, 1.0 / 30), 3);
    // The frame times BVH files actually write, rounded.
    EXPECT_EQ(min_segment_frames(0.1, 0.0333333), 3);
    EXPECT_EQ(min_segment_frames(0.2, 0.0333333), 6);
    EXPECT_EQ(min_segment_frames(0.5, 0.0333333), 15);
    EXPECT_EQ(min_segment_frames(0.1, 0.00833333), 12);
    EXPECT_EQ(min_segment_frames(0.1, 0.0083333), 12);
    EXPECT_EQ(min_segment_frames(0.5, 0.0083333), 60);
    EXPECT_EQ(min_segment_frames(0.1, 0.016667), 6);
    // Not a whole number of frames: round up.
    EXPECT_EQ(min_segment_frames(0.05, 1.0 / 30), 2);  // 1.5 frames
    EXPECT_EQ(min_segment_frames(0.11, 1.0 / 30), 4);  // 3.3 frames
    // Less than a frame still means one frame.
    EXPECT_EQ(min_segment_frames(0.001, 1.0 / 30), 1);
    EXPECT_EQ(min_segment_frames(-1.0, 1.0 / 30), 1);
}

TEST(MinSegmentFrames, BadFrameTimeIsAnErrorOnlyWhenItMatters) {
    EXPECT_EQ(min_segment_frames(0.0, 0.0), 1);
    EXPECT_THROW(min_segment_frames(0.1, 0.0), std::invalid_argument);
    EXPECT_THROW(min_segment_frames(0.1, -0.01), std::invalid_argument);
}

// Each segment carries its own frames' direction cells, two a frame in
// part_bones order, and none when no directions are given.
TEST(SegmentBuilder, SegmentsCarryTheirOwnFramesDirectionCells) {
    const std::vector<FrameKeys> frames = uniform_frames({7, 7, 7, 3, 3});
    std::vector<std::array<DirectionCell, kBoneCount>> cells(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        cells[f].fill(DirectionCell(100 * f + 1));  // 1, 101, 201, 301, 401 on every bone
        cells[f][9] = 65353;                        // but the head
    }
    cells[4][9] = kNoDirection;  // seen end-on on the last frame
    std::vector<Segment> out;
    SegmentBuilder builder(1, [&](const Segment& s) { out.push_back(s); });
    for (std::size_t f = 0; f < frames.size(); ++f) builder.add_frame(frames[f], &cells[f]);
    builder.finish();
    const auto torso = of_part(out, Part::torso);
    ASSERT_EQ(torso.size(), 2u);
    EXPECT_EQ(torso[0].directions, (std::vector<DirectionCell>{1, 65353, 101, 65353, 201, 65353}));
    EXPECT_EQ(torso[1].directions, (std::vector<DirectionCell>{301, 65353, 401, kNoDirection}));

    for (const Segment& s : build(frames, 1)) EXPECT_TRUE(s.directions.empty());
}

}  // namespace
}  // namespace posesketch
