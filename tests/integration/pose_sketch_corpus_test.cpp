// "More like this" on the shared corpus: for 200 frames picked at random
// (fixed seed), sketch_search(pose_sketch(clip, frame)) with the default
// ranking returns that frame in its first result. The only way it may not
// is a tie: a frame that the search cannot tell from it (the same ten
// direction cells, hence the same score) in a result that ranks earlier on
// clip order. Such ties are counted, checked to be truly identical to the
// search (and the frame's own result to come later at the same score), and
// reported. Every clip's first frame is asked too: many CMU takes of one
// subject start in the same rest pose, so there ties are expected.
#include <random>

#include <gtest/gtest.h>

#include "../extension/test_clips.h"
#include "features/body_frame.h"
#include "features/frame_encoding.h"
#include "query/shape_score.h"
#include "sql_connection.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

std::array<DirectionCell, kBoneCount> cells_of(const SqlConnection& db, long clip, long frame) {
    const SqlRows rows = db.rows(
        "SELECT v.vectors, k.up_axis FROM frame_vectors AS v JOIN clips AS c USING (clip_id) "
        "JOIN skeletons AS k USING (skeleton_id) WHERE v.clip_id = ? AND v.frame = ?",
        {std::to_string(clip), std::to_string(frame)});
    EXPECT_EQ(rows.size(), 1u);
    const std::string& blob = rows.at(0).at(0).value();
    return frame_direction_cells(decode_vectors(blob.data(), blob.size()), *up_axis_from_name(*rows[0][1]));
}

struct Outcome {
    int first = 0, tied = 0, tied_same_vectors = 0;
    std::string ties;
};

// One query; a failure unless the frame is first or in a true tie.
void ask(const SqlConnection& db, long clip, long frame, Outcome& outcome) {
    const std::string where = "clip " + std::to_string(clip) + " frame " + std::to_string(frame);
    SCOPED_TRACE(where);
    const std::string drawing = db.value("SELECT pose_sketch(?, ?)", {std::to_string(clip), std::to_string(frame)});
    const SqlRows top = db.rows("SELECT clip_id, start_frame, end_frame, best_frame, score FROM sketch_search(?) WHERE rank = 1",
                                {drawing});
    ASSERT_EQ(top.size(), 1u);
    const long got_clip = std::stol(*top[0][0]), start = std::stol(*top[0][1]), end = std::stol(*top[0][2]);
    const long best = std::stol(*top[0][3]);
    // Within half a direction cell of each bone: the frame's own score.
    EXPECT_LT(std::stod(*top[0][4]), 0.003);
    if (got_clip == clip && start <= frame && frame <= end) {
        ++outcome.first;
        return;
    }
    // Not this frame's result: only a frame the search sees as the same may be there.
    EXPECT_EQ(cells_of(db, got_clip, best), cells_of(db, clip, frame))
        << "rank 1 is clip " << got_clip << " frames " << start << " to " << end << ", best frame " << best
        << ", whose direction cells differ";
    EXPECT_TRUE(got_clip < clip || (got_clip == clip && start < frame)) << "a tie must rank first on clip order";
    const SqlRows own = db.rows(
        "SELECT rank, score FROM sketch_search(?1) WHERE clip_id = ?2 AND start_frame <= ?3 "
        "AND end_frame >= ?3",
        {drawing, std::to_string(clip), std::to_string(frame)});
    ASSERT_EQ(own.size(), 1u) << "the frame's own result is not among the first 100";
    EXPECT_EQ(*own[0][1], *top[0][4]) << "the frame's own result (rank " << *own[0][0] << ") scores otherwise";
    ++outcome.tied;
    const std::string vectors = "SELECT hex(vectors) FROM frame_vectors WHERE clip_id = ? AND frame = ?";
    const bool same = db.value(vectors, {std::to_string(got_clip), std::to_string(best)}) ==
                      db.value(vectors, {std::to_string(clip), std::to_string(frame)});
    outcome.tied_same_vectors += same;
    outcome.ties += "  " + where + ": tied with clip " + std::to_string(got_clip) + " frame " + std::to_string(best) +
                    ", its own result rank " + *own[0][0] + (same ? " (the same stored vectors)\n" : " (the same cells, other vectors)\n");
}

void report(const char* what, int asked, const Outcome& o) {
    std::printf("pose_sketch on %s: %d first, %d tied with a frame of the same ten direction cells ranked earlier on "
                "clip order (%d of them with the same stored vectors)\n",
                what, o.first, o.tied, o.tied_same_vectors);
    if (o.tied) std::printf("%s", o.ties.c_str());
    EXPECT_EQ(o.first + o.tied, asked) << what;
}

TEST(PoseSketchCorpus, TwoHundredRandomFramesComeBackFirst) {
    POSESKETCH_REQUIRE_CORPUS();
    const fs::path dir = fresh_temp_dir("pose-sketch-corpus");
    const fs::path path = dir / "corpus.db";
    std::string output;
    ASSERT_EQ(run_command(shell_quote(loader_path().string()) + " --quiet --jobs 2 " + shell_quote(path.string()) + " " +
                              shell_quote(corpus_dir().string()),
                          &output),
              0)
        << output;
    {
        const SqlConnection db(path, true);
        struct Clip {
            long id, frames;
        };
        std::vector<Clip> clips;
        long total = 0;
        for (const auto& row : db.rows("SELECT clip_id, frame_count FROM clips WHERE frame_count > 0 ORDER BY clip_id")) {
            clips.push_back({std::stol(*row[0]), std::stol(*row[1])});
            total += clips.back().frames;
        }
        ASSERT_EQ(db.value("SELECT count(*) FROM skeletons WHERE indexed = 0"), "0");
        // Frames uniformly over the corpus: a clip is picked as often as it has frames.
        std::mt19937_64 rng(2024);
        Outcome random;
        for (int i = 0; i < 200; ++i) {
            long pick = static_cast<long>(rng() % static_cast<std::uint64_t>(total));
            std::size_t c = 0;
            while (pick >= clips[c].frames) pick -= clips[c++].frames;
            ask(db, clips[c].id, pick, random);
        }
        report("200 random corpus frames", 200, random);
        Outcome firsts;
        for (const Clip& clip : clips) ask(db, clip.id, 0, firsts);
        report("the first frame of every clip", static_cast<int>(clips.size()), firsts);
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
