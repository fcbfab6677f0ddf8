// sketch_sequence() on a real SQLite database file of the demo clips: its
// rows against the join, written out by enumeration, of what sketch_search
// returns for each drawing; the occurrence it finds in the clip that makes
// the motion; the hidden columns and the plan; every error.
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "demo_database.h"
#include "query/sequence_join.h"
#include "sequence_brute_force.h"
#include "sql_connection.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

// Seen from the front: the performer's right arm on the viewer's left.
constexpr const char* kArmsDown =
    R"({"right_shoulder": [-20, 0], "right_elbow": [-22, -25], "right_wrist": [-23, -50],
        "left_shoulder": [20, 0], "left_elbow": [22, -25], "left_wrist": [23, -50]})";
constexpr const char* kArmsOut =
    R"({"right_shoulder": [-20, 0], "right_elbow": [-45, 0], "right_wrist": [-70, 0],
        "left_shoulder": [20, 0], "left_elbow": [45, 0], "left_wrist": [70, 0]})";
constexpr const char* kArmsUp =
    R"({"right_shoulder": [-20, 0], "right_elbow": [-22, 25], "right_wrist": [-24, 50],
        "left_shoulder": [20, 0], "left_elbow": [22, 25], "left_wrist": [24, 50]})";

std::string array_of(const std::vector<const char*>& drawings) {
    std::string json = "[";
    for (std::size_t i = 0; i < drawings.size(); ++i) json += std::string(i ? ", " : "") + drawings[i];
    return json + "]";
}

class SketchSequenceSql : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fresh_temp_dir("sketch-sequence");
        db_path_ = make_demo_database(dir_);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    void SetUp() override {
        ASSERT_FALSE(db_path_.empty());
        db_.emplace(db_path_);
    }

    double frame_time(std::int64_t clip) const {
        // All 17 digits: a gap of exactly min_gap_s must compare as the extension's does.
        return std::stod(db_->value("SELECT printf('%.17g', frame_time) FROM clips WHERE clip_id = ?", {std::to_string(clip)}));
    }
    std::int64_t clip_named(const std::string& name) const {
        return std::stoll(db_->value("SELECT clip_id FROM clips WHERE name = ?", {name}));
    }

    static fs::path dir_, db_path_;
    std::optional<SqlConnection> db_;
};

fs::path SketchSequenceSql::dir_, SketchSequenceSql::db_path_;

// Each drawing's plain sketch_search (every run kept, lengths not weighed),
// limited as pose_limit limits it, joined by enumeration: the same rows, in
// the same order.
TEST_F(SketchSequenceSql, IsTheJoinOfEachDrawingsSketchSearch) {
    const std::vector<std::vector<const char*>> cases = {
        {kArmsOut, kArmsUp}, {kArmsUp, kArmsOut}, {kArmsDown, kArmsOut, kArmsUp}, {kArmsUp, kArmsDown}};
    const std::vector<std::string> options = {R"({"pose_limit": 40})", R"({"pose_limit": 200, "max_gap_s": 2})",
                                              R"({"pose_limit": 100, "min_gap_s": 0.3, "rank": "paper"})"};
    long rows_seen = 0;
    for (const auto& drawings : cases)
        for (const std::string& option : options) {
            const std::string context = array_of(drawings) + " " + option;
            SqlRows want_rows;
            std::vector<std::vector<SequencePose>> poses;
            const std::string each_options =
                db_->value("SELECT json_set(json_remove(?, '$.pose_limit', '$.max_gap_s', '$.min_gap_s'), "
                           "'$.limit', json_extract(?, '$.pose_limit'), '$.distinct_s', 0, '$.length_weight_deg', 0)",
                           {option, option});
            for (const char* d : drawings) {
                poses.emplace_back();
                for (const auto& r : db_->rows("SELECT clip_id, start_frame, end_frame, best_frame, score, matched_parts "
                                               "FROM sketch_search(?, ?)", {d, each_options}))
                    poses.back().push_back({std::stoll(*r[0]), std::stol(*r[1]), std::stol(*r[2]), std::stol(*r[3]),
                                            std::stod(*r[4]), std::stoi(*r[5])});
            }
            const double min_s = std::stod(db_->value("SELECT coalesce(json_extract(?, '$.min_gap_s'), 0)", {option}));
            const double max_s = std::stod(db_->value("SELECT coalesce(json_extract(?, '$.max_gap_s'), 1)", {option}));
            const auto want = search_testing::brute_force_sequences(
                poses, {min_s, max_s}, 100, [&](std::int64_t c) { return frame_time(c); });
            const auto got = db_->rows(
                "SELECT rank, clip_id, start_frame, end_frame, frames, score, matched_parts, duration_s "
                "FROM sketch_sequence(?, ?)", {array_of(drawings), option});
            ASSERT_EQ(got.size(), want.size()) << context;
            for (std::size_t i = 0; i < got.size(); ++i) {
                const std::string at = context + " row " + std::to_string(i);
                const SequenceResult& w = want[i];
                EXPECT_EQ(std::stol(*got[i][0]), w.rank) << at;
                EXPECT_EQ(std::stoll(*got[i][1]), w.clip_id) << at;
                EXPECT_EQ(std::stol(*got[i][2]), w.start_frame) << at;
                EXPECT_EQ(std::stol(*got[i][3]), w.end_frame) << at;
                std::string frames = "[";
                for (std::size_t f = 0; f < w.frames.size(); ++f) frames += (f ? "," : "") + std::to_string(w.frames[f]);
                EXPECT_EQ(*got[i][4], frames + "]") << at;
                // SQLite prints a double to 15 significant digits.
                EXPECT_NEAR(std::stod(*got[i][5]), w.score, 1e-9 * std::max(1.0, w.score)) << at;
                EXPECT_EQ(std::stoi(*got[i][6]), w.matched_parts) << at;
                EXPECT_NEAR(std::stod(*got[i][7]), w.duration_s, 1e-9) << at;
            }
            rows_seen += static_cast<long>(got.size());
        }
    EXPECT_GT(rows_seen, 10);
}

// arms_raised lifts both arms from the sides (0.5 s) over the head (1.7 s):
// out to the sides, then up, comes first from it; t_pose keeps them out.
TEST_F(SketchSequenceSql, FindsTheClipThatMakesTheMotion) {
    const auto rows = db_->rows(
        "SELECT c.name, s.frames, s.duration_s, s.matched_parts FROM sketch_sequence(?) AS s "
        "JOIN clips AS c USING (clip_id) ORDER BY s.rank LIMIT 3", {array_of({kArmsOut, kArmsUp})});
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(*rows[0][0], "arms_raised");
    EXPECT_EQ(*rows[0][3], "4");  // two arms in each drawing
    const std::int64_t clip = clip_named("arms_raised");
    const auto frames = db_->rows("SELECT value FROM json_each(?)", {*rows[0][1]});
    ASSERT_EQ(frames.size(), 2u);
    const double gap = (std::stod(*frames[1][0]) - std::stod(*frames[0][0])) * frame_time(clip);
    EXPECT_GT(gap, 0.0);
    EXPECT_LE(gap, 1.0);
    // Up then out: the way down, later in the same clip.
    const auto down = db_->rows(
        "SELECT s.frames FROM sketch_sequence(?) AS s WHERE s.clip_id = ? ORDER BY s.rank LIMIT 1",
        {array_of({kArmsUp, kArmsOut}), std::to_string(clip)});
    ASSERT_EQ(down.size(), 1u);
    EXPECT_GT(std::stol(db_->value("SELECT json_extract(?, '$[0]')", {*down[0][0]})),
              std::stol(*frames[1][0]));
    // Nothing raises its arms within a tenth of a second of holding them out.
    EXPECT_EQ(db_->value("SELECT count(*) FROM sketch_sequence(?, '{\"max_gap_s\": 0.1}') WHERE clip_id = ?",
                         {array_of({kArmsDown, kArmsUp}), std::to_string(clip)}),
              "0");
}

// clip_id = and IN filter each drawing's search before its pose_limit, as
// sketch_search's filter does, and the sequences before their limit.
TEST_F(SketchSequenceSql, ClipIdFilterAppliesBeforeTheLimits) {
    const std::string raised = std::to_string(clip_named("arms_raised"));
    const std::string tpose = std::to_string(clip_named("t_pose"));
    const std::string sketches = array_of({kArmsOut, kArmsUp});
    const std::string options = R"({"pose_limit": 5})";
    // Each drawing's 5 candidates among arms_raised and t_pose only.
    std::vector<std::vector<SequencePose>> poses;
    for (const char* d : {kArmsOut, kArmsUp}) {
        poses.emplace_back();
        for (const auto& r : db_->rows("SELECT clip_id, start_frame, end_frame, best_frame, score, matched_parts "
                                       "FROM sketch_search(?, '{\"limit\": 5}') WHERE clip_id IN (?, ?)",
                                       {d, raised, tpose}))
            poses.back().push_back({std::stoll(*r[0]), std::stol(*r[1]), std::stol(*r[2]), std::stol(*r[3]),
                                    std::stod(*r[4]), std::stoi(*r[5])});
    }
    const auto want = search_testing::brute_force_sequences(poses, {0.0, 1.0}, 100,
                                                            [&](std::int64_t c) { return frame_time(c); });
    const auto got = db_->rows("SELECT clip_id, frames FROM sketch_sequence(?, ?) WHERE clip_id IN (?, ?)",
                               {sketches, options, raised, tpose});
    ASSERT_FALSE(want.empty());
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(std::stoll(*got[i][0]), want[i].clip_id);
        std::string frames = "[";
        for (std::size_t f = 0; f < want[i].frames.size(); ++f) frames += (f ? "," : "") + std::to_string(want[i].frames[f]);
        EXPECT_EQ(*got[i][1], frames + "]");
    }
    // The limit counts the allowed clip's sequences: as many as it asks.
    const long in_clip = std::stol(db_->value("SELECT count(*) FROM sketch_sequence(?) WHERE clip_id = ?", {sketches, raised}));
    ASSERT_GE(in_clip, 3);
    EXPECT_EQ(db_->value("SELECT count(*) FROM sketch_sequence(?, '{\"limit\": 3}') WHERE clip_id = ?", {sketches, raised}), "3");
    EXPECT_EQ(db_->value("SELECT count(*) FROM sketch_sequence(?) WHERE clip_id = 999999", {sketches}), "0");
    std::string plan;
    for (const auto& r : db_->rows("EXPLAIN QUERY PLAN SELECT * FROM sketch_sequence(?) WHERE clip_id = ?", {sketches, raised}))
        plan += *r.back() + "\n";
    // idxNum 257: the sketches (1) and a clip_id = (kClipIdEquals, 256) taken by the table.
    EXPECT_NE(plan.find("VIRTUAL TABLE INDEX 257:"), std::string::npos) << plan;
}

TEST_F(SketchSequenceSql, HiddenColumnsLimitAndPlan) {
    const std::string sketches = array_of({kArmsOut, kArmsUp});
    const auto rows = db_->rows("SELECT sketches_json, options, rank FROM sketch_sequence(?, '{\"limit\": 2}')", {sketches});
    ASSERT_LE(rows.size(), 2u);
    ASSERT_FALSE(rows.empty());
    EXPECT_EQ(*rows[0][0], sketches);
    EXPECT_EQ(*rows[0][1], "{\"limit\": 2}");
    std::string plan;
    for (const auto& r : db_->rows("EXPLAIN QUERY PLAN SELECT * FROM sketch_sequence(?) ORDER BY rank", {sketches}))
        plan += *r.back() + "\n";
    EXPECT_EQ(plan.find("TEMP B-TREE"), std::string::npos) << plan;
    // The lateral form over a table of sequences.
    db_->rows("CREATE TEMP TABLE motions(name TEXT, drawings TEXT)");
    db_->rows("INSERT INTO motions VALUES ('lift', ?), ('lower', ?)", {sketches, array_of({kArmsUp, kArmsOut})});
    EXPECT_EQ(db_->value("SELECT count(DISTINCT m.name) FROM motions AS m, sketch_sequence(m.drawings) AS s"), "2");
}

TEST_F(SketchSequenceSql, ErrorsNameTheProblemAndTheDrawing) {
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence"),
              "sketch_sequence: the sketches argument is missing: call sketch_sequence(sketches_json [, options_json])");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence(NULL)"),
              "sketch_sequence: the sketches are NULL; pass a JSON array of 2 to 8 drawings");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence(?)", {std::string(kArmsUp)}),
              "sketch_sequence: sketches must be a JSON array of 2 to 8 drawings, got an object");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence(?)", {array_of({kArmsUp})}),
              "sketch_sequence: sketches must be a JSON array of 2 to 8 drawings, got an array of 1");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence(?)", {array_of({kArmsUp, R"({"head": [0, "1"]})"})}),
              "sketch_sequence: drawing 2 of 2: sketch joint 'head': y must be a finite number, got a string");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence(?, '{\"max_gap_s\": \"1\"}')", {array_of({kArmsUp, kArmsOut})}),
              "sketch_sequence: search option 'max_gap_s' must be a number of seconds in [0, 60], got a string");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence(?, '{\"min_gap_s\": 3}')", {array_of({kArmsUp, kArmsOut})}),
              "sketch_sequence: search option 'min_gap_s' (3.0) must not exceed 'max_gap_s' (1.0)");
    EXPECT_EQ(db_->error("SELECT * FROM sketch_sequence('[1, 2')").rfind("sketch_sequence: sketches are not valid JSON: ", 0),
              0u);
}

}  // namespace
}  // namespace posesketch
