// SegmentIndex: segments laid out per part and clip in time order, clips
// numbered in clip_id order, broken input reported.
#include "index/segment_index.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "index/combination_index.h"

namespace posesketch {
namespace {

std::string error_of(SegmentIndex& index) {
    try {
        index.finish();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(SegmentIndex, LaysSegmentsOutByPartAndClipInTimeOrder) {
    SegmentIndex index;
    // Added out of order, as a table scan by (part, key) gives them.
    index.add(Part::torso, 7, 40, 10, 19);
    index.add(Part::torso, 3, 40, 0, 9);
    index.add(Part::torso, 3, 12, 5, 5);
    index.add(Part::right_arm, 2, 99, 0, 3);
    index.add(Part::torso, 7, 12, 0, 4);
    index.finish();

    ASSERT_EQ(index.clip_count(), 3u);
    EXPECT_EQ(index.clip_id(0), 12);
    EXPECT_EQ(index.clip_id(1), 40);
    EXPECT_EQ(index.clip_id(2), 99);
    EXPECT_EQ(index.segment_count(), 5u);

    auto list = [&](Part p, std::uint32_t clip) {
        std::string s;
        for (auto* it = index.begin(p, clip); it != index.end(p, clip); ++it)
            s += std::to_string(it->start_frame) + "-" + std::to_string(it->end_frame) + ":" +
                 std::to_string(it->key) + " ";
        return s;
    };
    EXPECT_EQ(list(Part::torso, 0), "0-4:7 5-5:3 ");
    EXPECT_EQ(list(Part::torso, 1), "0-9:3 10-19:7 ");
    EXPECT_EQ(list(Part::torso, 2), "");
    EXPECT_EQ(list(Part::right_arm, 0), "");
    EXPECT_EQ(list(Part::right_arm, 2), "0-3:2 ");
    EXPECT_EQ(list(Part::left_leg, 1), "");
    EXPECT_GT(index.memory_bytes(), 0u);
}

TEST(SegmentIndex, EmptyIndexHasNoClipsAndNoRuns) {
    SegmentIndex index;
    index.finish();
    EXPECT_EQ(index.clip_count(), 0u);
    EXPECT_EQ(index.combinations(0b11111).combination_count(), 0u);
}

TEST(SegmentIndex, BrokenSegmentsAreReported) {
    SegmentIndex overlap;
    overlap.add(Part::left_leg, 1, 3, 0, 10);
    overlap.add(Part::left_leg, 2, 3, 5, 12);
    EXPECT_EQ(error_of(overlap),
              "index is inconsistent: left_leg segments of clip 3 overlap at frames 5..10; rebuild the index");

    SegmentIndex backwards;
    backwards.add(Part::torso, 1, 8, 6, 2);
    EXPECT_EQ(error_of(backwards),
              "index is inconsistent: a torso segment of clip 8 ends (frame 2) before it starts (frame 6); "
              "rebuild the index");

    SegmentIndex fine;
    // The same frames in two clips, or in two parts, are no overlap.
    fine.add(Part::torso, 1, 8, 0, 10);
    fine.add(Part::torso, 1, 9, 0, 10);
    fine.add(Part::right_arm, 1, 8, 0, 10);
    EXPECT_EQ(error_of(fine), "(no error)");

    SegmentIndex huge;
    EXPECT_THROW(huge.add(Part::torso, 1, 8, 0, 1L << 40), std::invalid_argument);
    EXPECT_THROW(huge.add(Part::torso, 1, 8, -1, 3), std::invalid_argument);
}

TEST(SegmentIndex, MisuseIsALogicError) {
    SegmentIndex index;
    EXPECT_THROW(index.combinations(1), std::logic_error);
    index.finish();
    EXPECT_THROW(index.add(Part::torso, 1, 1, 0, 0), std::logic_error);
    EXPECT_THROW(index.combinations(0), std::invalid_argument);
    EXPECT_THROW(index.combinations(32), std::invalid_argument);
}

}  // namespace
}  // namespace posesketch
