// The sequence search over an index of every segment against a brute force
// over the frames: each drawing's results scanned frame by frame (the search's
// brute force, tests/support/search_brute_force.h) and every chain of them
// enumerated (tests/support/sequence_brute_force.h). Then the drawings' JSON
// and the errors that say which drawing is bad.
#include "query/sequence.h"

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "index/segment_index.h"
#include "search_brute_force.h"
#include "sequence_brute_force.h"

namespace posesketch {
namespace {

using namespace search_testing;

// Clips whose keys take each sketch's candidates in turn, 25 frames at a time.
std::vector<Clip> clips_for(std::mt19937& rng, const std::vector<Sketch>& sketches, const IndexConfig& config,
                            double tolerance) {
    std::vector<std::vector<Clip>> each;
    for (const Sketch& s : sketches) each.push_back(random_clips(rng, s, config, tolerance));
    std::vector<Clip> clips = each[0];
    for (std::size_t c = 0; c < clips.size(); ++c) {
        std::vector<FrameKeys> keys;
        for (std::size_t f = 0; f < clips[c].keys.size(); ++f) {
            const auto& from = each[(f / 25) % each.size()];
            const Clip& source = from[c % from.size()];
            keys.push_back(source.keys[f % source.keys.size()]);
        }
        clips[c].keys = keys;
    }
    return clips;
}

TEST(Sequence, MatchesABruteForceOverTheFrames) {
    std::mt19937 rng(4242);
    long rows = 0, multi = 0, limited_poses = 0;
    for (int trial = 0; trial < 120; ++trial) {
        const IndexConfig config = random_config(rng);
        std::vector<Sketch> sketches;
        const std::size_t n = 2 + rng() % 2;
        for (std::size_t i = 0; i < n; ++i) sketches.push_back(random_sketch(rng));
        SequenceOptions options;
        options.search.tolerance_deg = (rng() % 2) ? 10.0 : 30.0;
        options.search.rank = trial % 3 ? RankMode::shape : RankMode::paper;
        options.search.distinct_s = 0.0;  // the brute force keeps every result
        options.search.limit = (rng() % 3) ? 1000 : 1 + static_cast<long>(rng() % 5);
        options.pose_limit = (rng() % 2) ? 100000 : 1 + static_cast<long>(rng() % 30);
        options.min_gap_s = (rng() % 3 == 0) ? 0.2 : 0.0;
        options.max_gap_s = options.min_gap_s + 0.5 * static_cast<double>(1 + rng() % 4);
        const auto clips = clips_for(rng, sketches, config, options.search.tolerance_deg);
        SegmentIndex index;
        index_every_segment(clips, 1, index);
        SyntheticFrames frames(clips);

        std::vector<std::vector<SequencePose>> poses(n);
        SearchOptions each = options.search;
        each.limit = options.pose_limit;
        for (std::size_t i = 0; i < n; ++i) {
            const auto found = brute_force(sketches[i], each, config, clips, 1, &frames);
            limited_poses += static_cast<long>(found.size()) == each.limit;
            for (const Expected& e : found)
                poses[i].push_back({e.clip, e.start, e.end, e.best, e.score, bits(e.parts)});
        }
        const auto want = brute_force_sequences(poses, {options.min_gap_s, options.max_gap_s}, options.search.limit,
                                                [&](std::int64_t c) { return frames.frame_time(c); });
        const auto got = search_sequence(sketches, options, config, index, frames);
        const std::string context = "trial " + std::to_string(trial);
        ASSERT_EQ(got.size(), want.size()) << context;
        for (std::size_t r = 0; r < got.size(); ++r) {
            const std::string at = context + " row " + std::to_string(r);
            EXPECT_EQ(got[r].rank, static_cast<long>(r) + 1) << at;
            EXPECT_EQ(got[r].clip_id, want[r].clip_id) << at;
            EXPECT_EQ(got[r].start_frame, want[r].start_frame) << at;
            EXPECT_EQ(got[r].end_frame, want[r].end_frame) << at;
            EXPECT_EQ(got[r].frames, want[r].frames) << at;
            EXPECT_NEAR(got[r].score, want[r].score, 1e-6) << at;
            EXPECT_EQ(got[r].matched_parts, want[r].matched_parts) << at;
            EXPECT_DOUBLE_EQ(got[r].duration_s, want[r].duration_s) << at;
        }
        rows += static_cast<long>(got.size());
        multi += got.size() > 1;
    }
    // The random data must make sequences, several at a time, and limit the poses.
    EXPECT_GT(rows, 300);
    EXPECT_GT(multi, 30);
    EXPECT_GT(limited_poses, 30);
}

std::string sketches_error(const std::string& json) {
    try {
        parse_sketches_json(json);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no error)";
}

constexpr const char* kArms = R"({"right_shoulder": [0, 0], "right_elbow": [1, 1], "right_wrist": [2, 2]})";

TEST(Sequence, DrawingsJson) {
    const auto two = parse_sketches_json(std::string("[") + kArms + "," + kArms + "]");
    ASSERT_EQ(two.size(), 2u);
    EXPECT_TRUE(two[1].constrained(Part::right_arm));
    // y down: the second drawing's arm points down.
    const auto down = parse_sketches_json(std::string("[") + kArms + "," + kArms + "]", {true});
    EXPECT_LT(down[1].bone(Bone::right_forearm)->y, 0.0);

    EXPECT_EQ(sketches_error("{}"), "sketches must be a JSON array of 2 to 8 drawings, got an object");
    EXPECT_EQ(sketches_error(std::string("[") + kArms + "]"),
              "sketches must be a JSON array of 2 to 8 drawings, got an array of 1");
    std::string nine = "[";
    for (int i = 0; i < 9; ++i) nine += std::string(i ? "," : "") + kArms;
    EXPECT_EQ(sketches_error(nine + "]"), "sketches must be a JSON array of 2 to 8 drawings, got an array of 9");
    EXPECT_EQ(sketches_error("[1, 2").rfind("sketches are not valid JSON: parse error at line 1, column 6", 0), 0u)
        << sketches_error("[1, 2");
    EXPECT_EQ(sketches_error(std::string("[") + kArms + R"(, {"head": [0, 0], "nose": [1, 1]}])"),
              "drawing 2 of 2: unknown joint name 'nose' in sketch; the joints are " +
                  sketches_error(R"([{"nose": [0, 0]}, {}])").substr(std::string("drawing 1 of 2: unknown joint name 'nose' in sketch; the joints are ").size()));
    const std::string nothing = sketches_error(std::string("[") + kArms + R"(, {"head": [0, 0]}, )" + kArms + "]");
    EXPECT_EQ(nothing.rfind("drawing 2 of 3: sketch has nothing to match", 0), 0u) << nothing;
}

TEST(Sequence, Errors) {
    SegmentIndex index;
    index.finish();
    std::vector<Clip> none;
    SyntheticFrames frames(none);
    const auto error = [&](std::size_t n, const SequenceOptions& options) -> std::string {
        try {
            search_sequence(std::vector<Sketch>(n, parse_sketch_json(kArms)), options, IndexConfig{}, index, frames);
        } catch (const std::invalid_argument& e) {
            return e.what();
        }
        return "(no error)";
    };
    EXPECT_EQ(error(2, SequenceOptions{}), "(no error)");
    EXPECT_EQ(error(1, SequenceOptions{}), "a sequence takes 2 to 8 drawings, got 1");
    SequenceOptions bad;
    bad.search.tolerance_deg = 50;
    EXPECT_EQ(error(2, bad).rfind("drawing 1 of 2: search option 'tolerance_deg' must lie in [0, 45]", 0), 0u) << error(2, bad);
    bad = SequenceOptions{};
    bad.min_gap_s = 2.0;
    EXPECT_EQ(error(2, bad).rfind("search option 'min_gap_s' must lie in [0, max_gap_s]", 0), 0u) << error(2, bad);
    bad = SequenceOptions{};
    bad.search.limit = 0;
    EXPECT_EQ(error(2, bad).rfind("search option 'limit' must lie in [1, 100000]", 0), 0u) << error(2, bad);
}

}  // namespace
}  // namespace posesketch
