#include "interval_join.h"

#include <map>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

MatchInterval interval(Part part, std::int64_t clip, long start, long end, PartKey key) {
    MatchInterval m;
    m.clip_id = clip;
    m.start_frame = start;
    m.end_frame = end;
    m.parts = part_bit(part);
    m.keys[static_cast<int>(part)] = key;
    return m;
}

using Row = std::tuple<std::int64_t, long, long, PartMask, std::vector<PartKey>>;

Row row(const MatchInterval& m) {
    std::vector<PartKey> keys;
    for (int p = 0; p < kPartCount; ++p)
        if (m.parts & (1u << p)) keys.push_back(m.keys[p]);
    return {m.clip_id, m.start_frame, m.end_frame, m.parts, keys};
}

std::vector<Row> rows(const std::vector<MatchInterval>& v) {
    std::vector<Row> out;
    for (const auto& m : v) out.push_back(row(m));
    return out;
}

TEST(IntervalJoin, HandWorked) {
    const std::vector<MatchInterval> right = {
        interval(Part::right_arm, 1, 0, 9, 11), interval(Part::right_arm, 1, 20, 29, 12),
        interval(Part::right_arm, 2, 5, 5, 13)};
    const std::vector<MatchInterval> left = {
        interval(Part::left_arm, 1, 5, 24, 21), interval(Part::left_arm, 2, 0, 4, 22),
        interval(Part::left_arm, 3, 0, 100, 23)};
    const auto joined = interval_join(right, left);
    const PartMask arms = part_bit(Part::right_arm) | part_bit(Part::left_arm);
    const std::vector<Row> expected = {Row{1, 5, 9, arms, {11, 21}}, Row{1, 20, 24, arms, {12, 21}}};
    EXPECT_EQ(rows(joined), expected);
    EXPECT_TRUE(interval_join(right, {}).empty());
    EXPECT_TRUE(interval_join({}, left).empty());
}

TEST(Overlay, HandWorked) {
    const std::vector<MatchInterval> a = {interval(Part::right_leg, 1, 0, 9, 5), interval(Part::right_leg, 1, 10, 12, 6)};
    const std::vector<MatchInterval> b = {interval(Part::torso, 1, 8, 20, 7), interval(Part::torso, 2, 3, 4, 8)};
    const auto pieces = overlay({&a, &b});
    const PartMask leg = part_bit(Part::right_leg), torso = part_bit(Part::torso);
    const std::vector<Row> expected = {
        Row{1, 0, 7, leg, {5}},          Row{1, 8, 9, leg | torso, {5, 7}},
        Row{1, 10, 12, leg | torso, {6, 7}}, Row{1, 13, 20, torso, {7}},
        Row{2, 3, 4, torso, {8}}};
    EXPECT_EQ(rows(pieces), expected);
}

TEST(UnionOfSegments, SortsTheLookupsOfSeveralKeys) {
    // Two keys' lookups appended one after the other, each ordered by (clip, start).
    std::vector<ClipInterval> found = {{1, 10, 19, 100}, {2, 0, 3, 100}, {1, 0, 9, 200}, {1, 30, 31, 200}};
    const auto merged = union_of_segments(Part::left_leg, found);
    const PartMask leg = part_bit(Part::left_leg);
    const std::vector<Row> expected = {Row{1, 0, 9, leg, {200}}, Row{1, 10, 19, leg, {100}},
                                       Row{1, 30, 31, leg, {200}}, Row{2, 0, 3, leg, {100}}};
    EXPECT_EQ(rows(merged), expected);
}

TEST(UnionOfSegments, OverlapMeansABrokenIndex) {
    try {
        union_of_segments(Part::torso, {{7, 0, 10, 1}, {7, 10, 12, 2}});
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("torso segments of clip 7 overlap at frames 10..10"), std::string::npos) << m;
    }
    try {
        union_of_segments(Part::right_arm, {{3, 9, 4, 1}});
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("clip 3 ends (frame 4) before it starts (frame 9)"),
                  std::string::npos)
            << e.what();
    }
}

// Random segmentations of a few clips: per frame, the index of the segment
// covering it (or -1), to compare against a frame-by-frame scan.
struct RandomList {
    std::vector<MatchInterval> intervals;
    std::map<std::int64_t, std::vector<int>> owner;  // clip -> per frame segment index
};

RandomList random_list(std::mt19937& rng, Part part, const std::map<std::int64_t, long>& clips) {
    RandomList list;
    std::uniform_int_distribution<int> length(1, 12);
    std::uniform_int_distribution<int> coin(0, 2);
    for (const auto& [clip, frames] : clips) {
        auto& owner = list.owner[clip];
        owner.assign(frames, -1);
        for (long f = 0; f < frames;) {
            const long end = std::min<long>(frames - 1, f + length(rng) - 1);
            if (coin(rng) != 0) {  // two thirds of the runs are present
                const int id = static_cast<int>(list.intervals.size());
                list.intervals.push_back(interval(part, clip, f, end, static_cast<PartKey>(rng() % 4)));
                for (long g = f; g <= end; ++g) owner[g] = id;
            }
            f = end + 1;
        }
    }
    return list;
}

// Maximal runs over which the tuple of covering segments is constant and at
// least `need` lists cover the frame.
std::vector<Row> scan(const std::vector<const RandomList*>& lists, const std::map<std::int64_t, long>& clips,
                      std::size_t need) {
    std::vector<Row> out;
    for (const auto& [clip, frames] : clips) {
        std::vector<int> prev;
        for (long f = 0; f <= frames; ++f) {
            std::vector<int> cur;
            std::size_t covering = 0;
            if (f < frames)
                for (const auto* l : lists) {
                    cur.push_back(l->owner.at(clip)[f]);
                    covering += cur.back() >= 0;
                }
            if (f == frames || covering < need) cur.clear();
            if (cur != prev) {
                if (!prev.empty()) std::get<2>(out.back()) = f - 1;
                if (!cur.empty()) {
                    MatchInterval m;
                    m.clip_id = clip;
                    for (std::size_t i = 0; i < lists.size(); ++i)
                        if (cur[i] >= 0) {
                            const MatchInterval& s = lists[i]->intervals[cur[i]];
                            m.parts |= s.parts;
                            for (int p = 0; p < kPartCount; ++p)
                                if (s.parts & (1u << p)) m.keys[p] = s.keys[p];
                        }
                    m.start_frame = m.end_frame = f;
                    out.push_back(row(m));
                }
            }
            prev = cur;
        }
    }
    return out;
}

TEST(IntervalJoin, MatchesAFrameByFrameScan) {
    std::mt19937 rng(99);
    for (int trial = 0; trial < 300; ++trial) {
        std::map<std::int64_t, long> clips;
        const int clip_count = 1 + trial % 4;
        for (int c = 0; c < clip_count; ++c) clips[c * 3 + 1 + trial % 2] = 1 + rng() % 80;
        const RandomList a = random_list(rng, Part::right_arm, clips);
        const RandomList b = random_list(rng, Part::left_arm, clips);
        const RandomList c = random_list(rng, Part::torso, clips);
        ASSERT_EQ(rows(interval_join(a.intervals, b.intervals)), scan({&a, &b}, clips, 2)) << trial;
        const auto ab = interval_join(a.intervals, b.intervals);
        ASSERT_EQ(rows(interval_join(ab, c.intervals)), scan({&a, &b, &c}, clips, 3)) << trial;
        ASSERT_EQ(rows(overlay({&a.intervals, &b.intervals, &c.intervals})), scan({&a, &b, &c}, clips, 1))
            << trial;
        ASSERT_EQ(rows(overlay({&a.intervals})), scan({&a}, clips, 1)) << trial;
    }
}

// A clip present in only one list, and clips interleaved between the lists.
TEST(IntervalJoin, ClipsMissingFromOneSide) {
    const std::vector<MatchInterval> a = {interval(Part::right_leg, 1, 0, 5, 1), interval(Part::right_leg, 4, 0, 5, 1)};
    const std::vector<MatchInterval> b = {interval(Part::left_leg, 2, 0, 5, 2), interval(Part::left_leg, 3, 0, 5, 2),
                                          interval(Part::left_leg, 4, 5, 9, 2)};
    const PartMask legs = part_bit(Part::right_leg) | part_bit(Part::left_leg);
    EXPECT_EQ(rows(interval_join(a, b)), (std::vector<Row>{Row{4, 5, 5, legs, {1, 2}}}));
    EXPECT_EQ(overlay({&a, &b}).size(), 6u);  // 1, 2, 3, then 4 in three pieces
}

}  // namespace
}  // namespace posesketch
