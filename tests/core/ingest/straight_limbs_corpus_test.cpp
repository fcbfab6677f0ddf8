// The straight-limb check's thresholds against real takes: no clip of the
// shared corpus is reported, though locked joints are real there.
#include "ingest/straight_limbs.h"

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "base/byte_source.h"
#include "ingest/clip_pipeline.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

class CheckingSink final : public ClipSink {
public:
    StraightLimbCheck check;
    std::vector<ClipWarning> warnings;
    void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis) override {}
    void frame(long, const double*, const BoneFrame* features, const std::array<PartKey, kPartCount>*) override {
        if (features) check.add_frame(*features);
    }
    void segment(const Segment&) override {}
    void end_clip(const ClipSummary& summary) override { warnings = summary.warnings; }
};

TEST(StraightLimbsCorpus, NoRealTakeIsReported) {
    POSESKETCH_REQUIRE_CORPUS();
    double most = 0.0;
    std::string where;
    int clips = 0;
    for (const auto& entry : fs::recursive_directory_iterator(testing::corpus_dir())) {
        if (entry.path().extension() != ".bvh") continue;
        FileSource source(entry.path().string());
        CheckingSink sink;
        process_clip(source, entry.path().string(), {}, sink);
        for (const ClipWarning& w : sink.warnings)
            EXPECT_NE(w.kind, WarningKind::straight_limb) << warning_text(entry.path().string(), w);
        for (int limb = 0; limb < 4; ++limb) {
            const double share =
                static_cast<double>(sink.check.straight_frames(limb)) / static_cast<double>(sink.check.frames());
            if (share > most) {
                most = share;
                where = entry.path().filename().string() + " limb " + std::to_string(limb);
            }
        }
        ++clips;
    }
    EXPECT_EQ(clips, 375);
    // Bandai Namco's solver holds knees and elbows at exactly 0° for long
    // stretches (a standing wave keeps a leg straight in 85% of its frames);
    // the threshold must stay clear of that.
    EXPECT_GT(most, 0.5);
    EXPECT_LT(most, StraightLimbCheck::kMinShare);
    std::printf("the straightest limb of the corpus: %.1f%% of its frames (%s)\n", 100 * most, where.c_str());
}

}  // namespace
}  // namespace posesketch
