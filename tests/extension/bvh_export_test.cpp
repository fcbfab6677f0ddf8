// bvh_export() on real database files: a clip exported and imported into a
// new database stores the very same rows; a range the same frames; the text
// says the right Frames: and Frame Time:; and every wrong call is an error
// naming it, in-process and from the sqlite3 shell with writefile().
#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>

#include "clip_tables.h"
#include "sql_connection.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

std::string sql_text(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
}

void expect_same_tables(const ClipTables& a, const ClipTables& b) {
    EXPECT_EQ(a.clip, b.clip);
    EXPECT_EQ(a.skeleton, b.skeleton);
    EXPECT_EQ(a.joints, b.joints);
    EXPECT_EQ(a.frames, b.frames);
    EXPECT_EQ(a.vectors, b.vectors);
    EXPECT_EQ(a.keys, b.keys);
    EXPECT_EQ(a.segments, b.segments);
}

class BvhExport : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("export");
        source_ = dir_ / "source.db";
        SqlConnection db(source_);
        // Values of 6, 9 and 17 significant digits: float32, decimal and
        // float64 blobs; a clip of another frame time; one with no legs (not
        // indexed), which is exported all the same.
        const std::vector<ClipSpec> specs = {
            {40, 1.0 / 30, 6, 1.0, 1}, {25, 1.0 / 120, 9, 1.0, 2}, {30, 0.0416667, 17, 1.0, 3},
            {12, 1.0 / 30, 6, 1.0, 4, false}};
        for (std::size_t i = 0; i < specs.size(); ++i) {
            const fs::path file = write_clip(dir_ / ("in" + std::to_string(i) + ".bvh"), specs[i]);
            EXPECT_EQ(db.value("SELECT bvh_import(?)", {file.string()}), std::to_string(i + 1));
        }
    }
    void TearDown() override { fs::remove_all(dir_); }

    // bvh_export(args) written to a file and imported into a fresh database;
    // returns that database.
    fs::path round_trip(const std::string& args, const std::string& tag) {
        const fs::path file = dir_ / (tag + ".bvh");
        {
            SqlConnection db(source_);
            std::ofstream(file, std::ios::binary) << db.value("SELECT bvh_export(" + args + ")");
        }
        const fs::path copy = dir_ / (tag + ".db");
        SqlConnection db(copy);
        EXPECT_EQ(db.value("SELECT bvh_import(?)", {file.string()}), "1");
        return copy;
    }

    fs::path dir_, source_;
};

TEST_F(BvhExport, AWholeClipImportedAgainStoresTheVerySameRows) {
    for (int clip = 1; clip <= 4; ++clip) {
        SCOPED_TRACE("clip " + std::to_string(clip));
        const fs::path copy = round_trip(std::to_string(clip), "clip" + std::to_string(clip));
        const SqlConnection source(source_, true), again(copy, true);
        const ClipTables a = clip_tables(source, clip), b = clip_tables(again, 1);
        EXPECT_FALSE(a.frames.empty());
        EXPECT_EQ(a.vectors.empty(), clip == 4);  // the clip without legs is not indexed
        expect_same_tables(a, b);
    }
}

TEST_F(BvhExport, ARangeHasExactlyItsFramesRenumberedFromZero) {
    const fs::path copy = round_trip("1, 7, 19", "range");
    const SqlConnection source(source_, true), again(copy, true);
    EXPECT_EQ(again.value("SELECT frame_count FROM clips"), "13");
    const ClipTables a = clip_tables(source, 1, 7, 19), b = clip_tables(again, 1, 0, 12);
    EXPECT_EQ(a.frames.size(), 13u);
    EXPECT_EQ(a.frames, b.frames);
    EXPECT_EQ(a.vectors, b.vectors);
    EXPECT_EQ(a.keys, b.keys);
    EXPECT_EQ(a.joints, b.joints);
    // One frame is a range too.
    const fs::path one = round_trip("2, 24, 24", "one");
    EXPECT_EQ(clip_tables(SqlConnection(one, true), 1).frames,
              clip_tables(SqlConnection(source_, true), 2, 24, 24).frames);
}

TEST_F(BvhExport, TheTextHasTheHierarchyFramesAndFrameTimeAsImported) {
    const SqlConnection db(source_);
    const std::string text = db.value("SELECT bvh_export(2, 3, 7)");
    EXPECT_EQ(text.rfind("HIERARCHY\nROOT Hips\n", 0), 0u) << text.substr(0, 80);
    EXPECT_NE(text.find("\nMOTION\nFrames: 5\nFrame Time: 0.0083333\n"), std::string::npos);
    EXPECT_NE(text.find("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"), std::string::npos);
    EXPECT_NE(text.find("End Site"), std::string::npos);
    // Header plus five rows.
    const std::string motion = text.substr(text.find("Frame Time:"));
    EXPECT_EQ(std::count(motion.begin(), motion.end(), '\n'), 6);
    // The stored values as the file wrote them (6 significant digits here).
    const GeneratedClip clip = make_clip({40, 1.0 / 30, 6, 1.0, 1});
    const std::string first_row = db.value("SELECT bvh_export(1, 0, 0)");
    std::istringstream row(first_row.substr(first_row.find('\n', first_row.find("Frame Time:")) + 1));
    for (double want : clip.values[0]) {
        double got = 0;
        row >> got;
        EXPECT_EQ(got, want);
    }
}

TEST_F(BvhExport, AClipOfNoFramesExportsItsRestPose) {
    std::string text = make_clip({1}).text;
    text = text.substr(0, text.find("Frames:")) + "Frames: 0\nFrame Time: 0.04\n";
    write_text(dir_ / "rest.bvh", text);
    const SqlConnection db(source_);
    EXPECT_EQ(db.value("SELECT bvh_import(?)", {(dir_ / "rest.bvh").string()}), "5");
    const std::string out = db.value("SELECT bvh_export(5)");
    EXPECT_NE(out.find("\nFrames: 0\nFrame Time: 0.04\n"), std::string::npos);
    EXPECT_EQ(db.error("SELECT bvh_export(5, 0, 0)"),
              "bvh_export: frame 0 is outside clip 5 ('rest'), which has no frames");
}

TEST_F(BvhExport, WrongCallsAreErrorsNamingTheProblemAndNullGivesNull) {
    const SqlConnection db(source_);
    EXPECT_EQ(db.error("SELECT bvh_export(99)"), "bvh_export: no clip 99 in this database");
    EXPECT_EQ(db.error("SELECT bvh_export(1, 0, 40)"),
              "bvh_export: frame 40 is outside clip 1 ('in0'), whose frames are 0 to 39");
    EXPECT_EQ(db.error("SELECT bvh_export(1, -1, 3)"),
              "bvh_export: frame -1 is outside clip 1 ('in0'), whose frames are 0 to 39");
    EXPECT_EQ(db.error("SELECT bvh_export(1, 9, 3)"), "bvh_export: first frame 9 is after last frame 3");
    EXPECT_EQ(db.error("SELECT bvh_export('seven')"), "bvh_export: clip_id must be an integer, got a text value");
    EXPECT_EQ(db.error("SELECT bvh_export(1, 2.5, 3)"),
              "bvh_export: first_frame must be an integer, got the real 2.5");
    EXPECT_EQ(db.error("SELECT bvh_export(1, 2)"), "wrong number of arguments to function bvh_export()");
    for (const char* sql : {"SELECT bvh_export(NULL)", "SELECT bvh_export(1, NULL, 3)", "SELECT bvh_export(1, 0, NULL)"}) {
        const SqlRows rows = db.rows(sql);
        ASSERT_EQ(rows.size(), 1u) << sql;
        EXPECT_FALSE(rows[0][0]) << sql;
    }
    EXPECT_EQ(db.value("SELECT length(bvh_export(1.0, 0.0, 1.0)) > 0"), "1");  // whole reals are integers
}

// A connection keeps the skeletons it has read only while the database does
// not change: a change by another connection, or its own inside a
// transaction, is read again.
TEST_F(BvhExport, AChangedSkeletonIsReadAgain) {
    const SqlConnection db(source_);
    const std::string joint = "UPDATE joints SET offset_x = ? WHERE joint_index = 1 AND skeleton_id = (SELECT skeleton_id FROM clips WHERE clip_id = 1)";
    EXPECT_EQ(db.value("SELECT instr(bvh_export(1, 0, 0), 'OFFSET 123 ')"), "0");
    {
        const SqlConnection other(source_);
        other.rows(joint, {"123"});
    }
    EXPECT_NE(db.value("SELECT instr(bvh_export(1, 0, 0), 'OFFSET 123 ')"), "0");
    db.rows("BEGIN");
    db.rows(joint, {"456"});
    EXPECT_NE(db.value("SELECT instr(bvh_export(1, 0, 0), 'OFFSET 456 ')"), "0");
    db.rows("ROLLBACK");
    EXPECT_NE(db.value("SELECT instr(bvh_export(1, 0, 0), 'OFFSET 123 ')"), "0");
    // A clip asked for before it exists is found once it does.
    EXPECT_EQ(db.error("SELECT pose_svg(5, 0)"), "pose_svg: no clip 5 in this database");
    EXPECT_EQ(db.value("SELECT bvh_import(?)", {write_clip(dir_ / "late.bvh", {8, 1.0 / 30, 6, 1.0, 9}).string()}), "5");
    EXPECT_EQ(db.value("SELECT pose_svg(5, 0) LIKE '<svg %'"), "1");
}

TEST_F(BvhExport, ADatabaseWithoutThePosesketchTablesSaysSo) {
    const SqlConnection db(dir_ / "empty.db");
    EXPECT_EQ(db.error("SELECT bvh_export(1)"),
              "bvh_export: no posesketch schema in this database (import a clip first)");
}

// The README's example, in the stock sqlite3 shell with the extension loaded.
TEST_F(BvhExport, TheShellWritesARangeToAFileWithWritefile) {
    const fs::path out = dir_ / "kick.bvh";
    std::string output;
    const int status = run_command(extension_host_prefix() + "sqlite3 " + shell_quote(source_.string()) + " " +
                                       shell_quote(".load " + extension_path().string()) + " " +
                                       shell_quote("SELECT writefile(" + sql_text(out.string()) +
                                                   ", bvh_export(1, 10, 20));"),
                                   &output);
    ASSERT_EQ(status, 0) << output;
    const SqlConnection db(source_, true);
    EXPECT_EQ(output, std::to_string(read_file(out).size()) + "\n");
    EXPECT_EQ(read_file(out), db.value("SELECT bvh_export(1, 10, 20)"));
}

}  // namespace
}  // namespace posesketch
