// Which clips a search may return (query/allowed_clips.h), by clip_id and by
// an index's dense clip numbers.
#include "query/allowed_clips.h"

#include <gtest/gtest.h>

namespace posesketch {
namespace {

TEST(AllowedClips, EveryClipByDefaultAndOnlyTheNamedOnes) {
    const AllowedClips every;
    EXPECT_TRUE(every.every_clip());
    EXPECT_TRUE(every.allows(-5));
    const AllowedClips some = AllowedClips::only({7, 3, 7, 12});
    EXPECT_FALSE(some.every_clip());
    EXPECT_TRUE(some.allows(3));
    EXPECT_TRUE(some.allows(12));
    EXPECT_FALSE(some.allows(4));
    EXPECT_EQ(some.clip_ids(), (std::vector<std::int64_t>{3, 7, 12}));
    EXPECT_FALSE(AllowedClips::only({}).allows(3));
}

TEST(AllowedClips, DenseFilterFollowsTheIndexsClipNumbers) {
    SegmentIndex index;
    for (std::int64_t clip : {40, 10, 30})
        index.add(Part::torso, 0, clip, 0, 9, nullptr);
    index.finish();
    const DenseClipFilter filter(AllowedClips::only({30, 99}), index);
    EXPECT_FALSE(filter.every_clip());
    for (std::uint32_t c = 0; c < index.clip_count(); ++c) EXPECT_EQ(filter.allows(c), index.clip_id(c) == 30) << c;
    EXPECT_TRUE(DenseClipFilter(AllowedClips(), index).every_clip());
    // Nothing allowed in an index of no clips still filters.
    EXPECT_FALSE(DenseClipFilter(AllowedClips::only({1}), SegmentIndex()).every_clip());
}

}  // namespace
}  // namespace posesketch
