// posesketch-load as a user runs it: the real binary, its exit codes, its
// messages and summary, and the databases it leaves.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "../extension/test_clips.h"
#include "base/version.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

struct LoadRun {
    int status = -1;
    std::string out;  // stdout
    std::string err;  // stderr
};

LoadRun load(const std::string& arguments, const fs::path& dir) {
    const fs::path err = dir / "stderr.txt";
    LoadRun run;
    // stderr to a file: a pipe, never a terminal, so no progress line.
    // run_command adds 2>&1 after the command; the group keeps stderr apart.
    run.status = run_command("(" + shell_quote(loader_path().string()) + " " + arguments + " 2>" +
                                 shell_quote(err.string()) + ")",
                             &run.out);
    std::ifstream in(err, std::ios::binary);
    run.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return run;
}

std::string sql(const fs::path& db, const std::string& query) {
    std::string out;
    run_command("sqlite3 " + shell_quote(db.string()) + " " + shell_quote(query), &out);
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
}

std::string q(const fs::path& p) { return shell_quote(p.string()); }

std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class LoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_TRUE(fs::exists(loader_path())) << loader_path() << " is missing: build posesketch-load first";
        dir_ = fresh_temp_dir("loader");
        db_ = dir_ / "db" / "clips.db";
        fs::create_directories(db_.parent_path());
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path clip(const std::string& name, const ClipSpec& spec) { return write_clip(dir_ / "in" / name, spec); }

    fs::path dir_;
    fs::path db_;
};

TEST_F(LoaderTest, DirectoriesAreSearchedForBvhFilesInPathOrder) {
    clip("b.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1});
    clip("a/z.BVH", ClipSpec{11, 1.0 / 30, 6, 1.0, 2});
    clip("a/y.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 3});
    write_text(dir_ / "in" / "notes.txt", "not a clip");
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out.rfind("imported 3, skipped 0, failed 0 (33 frames, ", 0), 0u) << run.out;
    EXPECT_NE(run.out.find(" frames/s)\n"), std::string::npos) << run.out;
    EXPECT_EQ(run.err, "");
    EXPECT_EQ(sql(db_, "SELECT group_concat(clip_id || ':' || name, ' ') FROM clips"), "1:y 2:z 3:b");
}

TEST_F(LoaderTest, BadFileIsReportedAndTheOthersImported) {
    ClipSpec broken;
    broken.broken_frame = 3;
    const GeneratedClip generated = make_clip(broken);
    clip("1.bvh", {});
    write_text(dir_ / "in" / "2.bvh", generated.text);
    clip("3.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 3});
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in") + " " + q(dir_ / "missing.bvh"), dir_);
    EXPECT_EQ(run.status, 1);
    const std::string bad_line = (dir_ / "in" / "2.bvh").string() + ":" + std::to_string(generated.header_lines + 4) +
                                 ": expected a number in frame row, found '1.5x'\n";
    EXPECT_NE(run.err.find(bad_line), std::string::npos) << run.err;
    EXPECT_NE(run.err.find((dir_ / "missing.bvh").string() + ": no such file or directory\n"), std::string::npos)
        << run.err;
    EXPECT_EQ(run.out.rfind("imported 2, skipped 0, failed 2 (20 frames, ", 0), 0u) << run.out;
    EXPECT_EQ(sql(db_, "SELECT group_concat(name) FROM clips"), "1,3");
}

TEST_F(LoaderTest, RerunSkipsAndReplaceReimports) {
    clip("a.bvh", {});
    clip("b.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1});
    const std::string args = q(db_) + " " + q(dir_ / "in");
    ASSERT_EQ(load(args, dir_).status, 0);
    LoadRun again = load(args, dir_);
    EXPECT_EQ(again.status, 0);
    EXPECT_EQ(again.out.rfind("imported 0, skipped 2, failed 0 (0 frames, ", 0), 0u) << again.out;
    LoadRun parallel = load("--jobs 2 " + args, dir_);
    EXPECT_EQ(parallel.out.rfind("imported 0, skipped 2, failed 0 (0 frames, ", 0), 0u) << parallel.out;
    LoadRun replaced = load("--replace --jobs 2 " + args, dir_);
    EXPECT_EQ(replaced.status, 0);
    EXPECT_EQ(replaced.out.rfind("imported 2, skipped 0, failed 0 (20 frames, ", 0), 0u) << replaced.out;
    EXPECT_EQ(sql(db_, "SELECT count(*) || ' ' || (SELECT count(*) FROM frames) FROM clips"), "2 20");
}

TEST_F(LoaderTest, UnmappedRigIsImportedAndSaidNotIndexed) {
    ClipSpec legless;
    legless.legs = false;
    const fs::path path = clip("arms.bvh", legless);
    const LoadRun run = load(q(db_) + " " + q(path), dir_);
    EXPECT_EQ(run.status, 0);
    EXPECT_EQ(run.err, path.string() +
                           ": not indexed: no joint for pelvis, right_hip, right_knee, right_ankle, left_hip, "
                           "left_knee, left_ankle\n");
    EXPECT_EQ(sql(db_, "SELECT indexed FROM skeletons"), "0");
    const LoadRun quiet = load("--quiet --replace " + q(db_) + " " + q(path), dir_);
    EXPECT_EQ(quiet.status, 0);
    EXPECT_EQ(quiet.err, "");
    EXPECT_EQ(quiet.out, "");
}

TEST_F(LoaderTest, UpAxisAndRolesApplyToTheRun) {
    const fs::path path = clip("a.bvh", {});
    write_text(dir_ / "roles.json", R"({"left_wrist": "LeftForeArm"})");
    const LoadRun run = load("--up z --roles " + q(dir_ / "roles.json") + " " + q(db_) + " " + q(path), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    // The clip is Y-up: --up z is obeyed, and said to disagree.
    EXPECT_EQ(run.err, path.string() +
                           ": warning: up axis z was given, but the skeleton stands along +Y (pelvis to head, rest "
                           "pose); indexed with z as given (leave the up axis to auto to use y)\n");
    EXPECT_EQ(run.out.rfind("imported 1, skipped 0, failed 0, warnings 1 (10 frames, ", 0), 0u) << run.out;
    EXPECT_EQ(sql(db_, "SELECT up_axis || ' ' || role_overrides FROM skeletons"), R"(z {"left_wrist":"LeftForeArm"})");
    EXPECT_EQ(sql(db_, "SELECT role FROM joints WHERE name = 'LeftForeArm'"), "left_wrist");

    write_text(dir_ / "bad_roles.json", R"({"wrist": "LeftForeArm"})");
    const LoadRun bad = load("--roles " + q(dir_ / "bad_roles.json") + " " + q(db_) + " " + q(path), dir_);
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err.rfind("posesketch-load: ", 0), 0u) << bad.err;
    EXPECT_NE(bad.err.find("wrist"), std::string::npos) << bad.err;
}

TEST_F(LoaderTest, ZUpAndYUpFilesNeedNoUpOption) {
    ClipSpec spec;
    clip("y.bvh", spec);
    spec.z_up = true;
    clip("z.bvh", spec);
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");
    EXPECT_EQ(run.out.rfind("imported 2, skipped 0, failed 0 (20 frames, ", 0), 0u) << run.out;
    EXPECT_EQ(sql(db_, "SELECT group_concat(c.name || ':' || k.up_axis, ' ') FROM clips c JOIN skeletons k USING "
                       "(skeleton_id)"),
              "y:y z:z");
    // --up y on the Z-up file: as asked, with a warning; --up auto is the default.
    const LoadRun forced = load("--replace --up y " + q(db_) + " " + q(dir_ / "in" / "z.bvh"), dir_);
    EXPECT_NE(forced.err.find("z.bvh: warning: up axis y was given, but the skeleton stands along +Z"), std::string::npos)
        << forced.err;
    const LoadRun automatic = load("--replace --up auto " + q(db_) + " " + q(dir_ / "in" / "z.bvh"), dir_);
    EXPECT_EQ(automatic.err, "");
    EXPECT_EQ(sql(db_, "SELECT k.up_axis FROM clips c JOIN skeletons k USING (skeleton_id) WHERE c.name = 'z'"), "z");
}

TEST_F(LoaderTest, WarningsArePrintedWithTheirLineAndCounted) {
    ClipSpec spec;
    spec.frames = 4;
    spec.end_site_name = "4";
    spec.extra_row = true;
    const GeneratedClip generated = make_clip(spec);
    const fs::path odd = clip("odd.bvh", spec);
    clip("plain.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 5});
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, odd.string() +
                           ":22: warning: End Site followed by a name, '4': End Sites have no name in BVH, so it is "
                           "ignored\n" +
                           odd.string() + ":" + std::to_string(generated.header_lines + 5) +
                           ": warning: one frame row more than the 4 announced by 'Frames:': the 4 announced frames "
                           "are imported, this row is ignored\n");
    EXPECT_EQ(run.out.rfind("imported 2, skipped 0, failed 0, warnings 2 (14 frames, ", 0), 0u) << run.out;
    EXPECT_EQ(sql(db_, "SELECT group_concat(kind || '@' || line, ' ') FROM clip_warnings"),
              "named_end_site@22 extra_frame_row@" + std::to_string(generated.header_lines + 5));
    // Skipped files print nothing, and --quiet prints nothing at all.
    const LoadRun again = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(again.err, "");
    EXPECT_EQ(again.out.rfind("imported 0, skipped 2, failed 0 (0 frames, ", 0), 0u) << again.out;
    const LoadRun quiet = load("--quiet --replace --jobs 2 " + q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(quiet.status, 0);
    EXPECT_EQ(quiet.err + quiet.out, "");
}

TEST_F(LoaderTest, LimitsOnTheHierarchyAreFlags) {
    const fs::path path = clip("a.bvh", {});
    const LoadRun deep = load("--max-depth 3 " + q(db_) + " " + q(path), dir_);
    EXPECT_EQ(deep.status, 1);
    EXPECT_EQ(deep.err, path.string() +
                            ":18: hierarchy too deep: joint 'LeftToeBase' is 4 levels below ROOT, over the limit of 3 "
                            "(raise it with the max_depth option, --max-depth)\n");
    const LoadRun wide = load("--max-joints 24 " + q(db_) + " " + q(path), dir_);
    EXPECT_EQ(wide.status, 1);
    EXPECT_NE(wide.err.find(":112: too many joints: End Site of 'RightHand' is joint 25, over the limit of 24"),
              std::string::npos)
        << wide.err;
    EXPECT_EQ(load("--max-joints 25 --max-depth 6 " + q(db_) + " " + q(path), dir_).status, 0);
    for (const std::string& bad : {std::string("--max-joints 0"), std::string("--max-depth x"),
                                   std::string("--max-depth"), std::string("--max-joints -5")}) {
        const LoadRun run = load(bad + " " + q(db_) + " " + q(path), dir_);
        EXPECT_EQ(run.status, 2) << bad;
        EXPECT_NE(run.err.find("usage: posesketch-load"), std::string::npos) << bad << ": " << run.err;
    }
}

TEST_F(LoaderTest, ReindexRebuildsWithoutFiles) {
    clip("a.bvh", ClipSpec{50, 1.0 / 30, 6, 1.0, 1});
    ASSERT_EQ(load(q(db_) + " " + q(dir_ / "in"), dir_).status, 0);
    const LoadRun run = load("--reindex '{\"all\": {\"vertical_deg\": 45}}' " + q(db_), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out.rfind("re-indexed 50 frames (", 0), 0u) << run.out;
    EXPECT_NE(sql(db_, "SELECT value FROM posesketch_meta WHERE key = 'index_config'").find("\"vertical_deg\":[45,45]"),
              std::string::npos);
    const LoadRun bad = load("--reindex '{\"all\": 3}' " + q(db_), dir_);
    EXPECT_EQ(bad.status, 1);
    EXPECT_EQ(bad.err.rfind("posesketch-load: index config: all: expected an object", 0), 0u) << bad.err;
    EXPECT_EQ(load("--reindex '{}' " + q(db_) + " " + q(dir_ / "in"), dir_).status, 2);
}

// The loader's JSON inputs have the bounds of every JSON input: 100,000
// levels of '[' are an error, not a crash, and nothing is imported.
TEST_F(LoaderTest, DeeplyNestedJsonIsAnError) {
    const fs::path path = clip("a.bvh", {});
    ASSERT_EQ(load(q(db_) + " " + q(path), dir_).status, 0);
    const LoadRun reindex = load("--reindex " + q(std::string(100000, '[')) + " " + q(db_), dir_);
    EXPECT_EQ(reindex.status, 1);
    EXPECT_EQ(reindex.err, "posesketch-load: index config: arrays and objects nest deeper than 64 levels\n");
    write_text(dir_ / "deep.json", "{\"head\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
    const LoadRun roles = load("--replace --roles " + q(dir_ / "deep.json") + " " + q(db_) + " " + q(path), dir_);
    EXPECT_EQ(roles.status, 1);
    EXPECT_EQ(roles.err, "posesketch-load: role overrides: arrays and objects nest deeper than 64 levels\n");
    EXPECT_EQ(sql(db_, "SELECT count(*) || ' ' || (SELECT role_overrides FROM skeletons) FROM clips"), "1 {}");
}

// Two links to "." made the walk enumerate about 2^40 paths; a link to a
// file read it again. Every directory is entered once, every file imported
// once, whatever leads to it (under a timeout, so that a regression fails).
TEST_F(LoaderTest, SymbolicLinkLoopsEndAndEachFileImportsOnce) {
    clip("a.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1});
    clip("sub/b.bvh", ClipSpec{11, 1.0 / 30, 6, 1.0, 2});
    clip("sub/deeper/c.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 3});
    const fs::path in = dir_ / "in";
    fs::create_directory_symlink(".", in / "here");
    fs::create_directory_symlink(".", in / "again");
    fs::create_directory_symlink("..", in / "sub" / "up");
    fs::create_directory_symlink("../..", in / "sub" / "deeper" / "top");
    fs::create_symlink("sub/b.bvh", in / "z_link_to_b.bvh");
    std::string out;
    const int status = run_command("timeout 30 " + shell_quote(loader_path().string()) + " " + q(db_) + " " + q(in) +
                                       " " + q(in / "sub") + " " + q(in / "a.bvh"),
                                   &out);
    EXPECT_EQ(status, 0) << out;
    EXPECT_NE(out.find("imported 3, skipped 0, failed 0 ("), std::string::npos) << out;
    // Each under its path without links (the walk enters "in" itself first).
    EXPECT_EQ(sql(db_, "SELECT group_concat(name || '=' || substr(source_path, " + std::to_string(in.string().size() + 2) +
                           "), ' ') FROM clips"),
              "a=a.bvh b=sub/b.bvh c=sub/deeper/c.bvh");
}

// A FIFO blocked the loader forever in open(); a device or directory named
// as a file is no clip either. Refused with a reason; the rest imports.
TEST_F(LoaderTest, AnythingButARegularFileIsRefused) {
    const fs::path good = clip("good.bvh", {});
    const fs::path fifo = dir_ / "in" / "pipe.bvh";
    ASSERT_EQ(run_command("mkfifo " + q(fifo), nullptr), 0);
    for (const char* jobs : {"--jobs 0", "--jobs 2"}) {
        std::string out;
        const int status = run_command("timeout 30 " + shell_quote(loader_path().string()) + " " + jobs + " --replace " +
                                           q(db_) + " " + q(fifo) + " /dev/null " + q(good),
                                       &out);
        EXPECT_EQ(status, 1) << jobs << ": " << out;
        EXPECT_NE(out.find(fifo.string() + ": not a regular file but a FIFO (named pipe)\n"), std::string::npos) << out;
        EXPECT_NE(out.find("/dev/null: not a regular file but a character device\n"), std::string::npos) << out;
        EXPECT_NE(out.find("imported 1, skipped 0, failed 2 ("), std::string::npos) << out;
    }
    // In a directory a FIFO is not listed at all: only regular *.bvh files are.
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out.rfind("imported 0, skipped 1, failed 0 (", 0), 0u) << run.out;
}

TEST_F(LoaderTest, NothingToImportIsSaidWithItsOwnStatus) {
    fs::create_directories(dir_ / "empty" / "inside");
    write_text(dir_ / "empty" / "inside" / "notes.txt", "no clips here");
    LoadRun run = load(q(db_) + " " + q(dir_ / "empty"), dir_);
    EXPECT_EQ(run.status, 3);
    EXPECT_EQ(run.err, (dir_ / "empty").string() + ": no *.bvh file in this directory or below it\n"
                       "posesketch-load: nothing to import: no *.bvh file in the paths given\n");
    // Beside files that import, an empty directory is only a note.
    run = load(q(db_) + " " + q(dir_ / "empty") + " " + q(clip("a.bvh", {})), dir_);
    EXPECT_EQ(run.status, 0);
    EXPECT_EQ(run.err, (dir_ / "empty").string() + ": no *.bvh file in this directory or below it\n");
}

// A skipped file says why when it is not just the same file again: its
// content came from elsewhere, or this run's --up or --roles differ from the
// import's and only --replace applies them.
TEST_F(LoaderTest, SkippedFilesSayWhichClipHoldsThemAndHintAtReplace) {
    const fs::path a = clip("a.bvh", {});
    ASSERT_EQ(load(q(db_) + " " + q(a), dir_).status, 0);
    LoadRun run = load(q(db_) + " " + q(a), dir_);
    EXPECT_EQ(run.err, "");  // the same file again: the summary says it
    fs::copy_file(a, dir_ / "in" / "copy.bvh");
    run = load(q(db_) + " " + q(dir_ / "in" / "copy.bvh"), dir_);
    EXPECT_EQ(run.status, 0);
    EXPECT_EQ(run.err, (dir_ / "in" / "copy.bvh").string() + ": skipped: its content is already clip 1 'a' (from " +
                           a.string() + ")\n");
    write_text(dir_ / "roles.json", R"({"head": "Neck"})");
    run = load("--up z --roles " + q(dir_ / "roles.json") + " " + q(db_) + " " + q(a), dir_);
    EXPECT_EQ(run.err, a.string() +
                           ": skipped: its content is already clip 1 'a', imported with up axis y and no role overrides; "
                           "--replace imports it again with --up z and roles {\"head\":\"Neck\"}\n");
    EXPECT_EQ(load("--quiet --up z " + q(db_) + " " + q(a), dir_).err, "");
    // With the up axis left to the skeleton (auto) only other roles are news.
    EXPECT_EQ(load("--up auto " + q(db_) + " " + q(a), dir_).err, "");
}

TEST_F(LoaderTest, ADatabaseErrorNamesTheDatabase) {
    write_text(db_, "this is a text file, not a database\n");
    const LoadRun run = load(q(db_) + " " + q(clip("a.bvh", {})), dir_);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(run.err, "posesketch-load: " + db_.string() + ": file is not a database\n");
    EXPECT_EQ(load("--reindex '{}' " + q(db_), dir_).err, "posesketch-load: " + db_.string() + ": file is not a database\n");
}

// The same text as SQL's bvh_export(), written through the same code.
std::string sql_export(const fs::path& db, const std::string& args, const fs::path& out) {
    std::string output;
    run_command(extension_host_prefix() + "sqlite3 " + q(db) + " " + shell_quote(".load " + extension_path().string()) +
                    " " + shell_quote("SELECT writefile('" + out.string() + "', bvh_export(" + args + "))"),
                &output);
    return file_bytes(out);
}

TEST_F(LoaderTest, ExportWritesAClipOrARangeAsBvhExportDoes) {
    clip("a.bvh", ClipSpec{30, 1.0 / 30, 6, 1.0, 1});
    ASSERT_EQ(load(q(db_) + " " + q(dir_ / "in"), dir_).status, 0);
    const fs::path whole = dir_ / "whole.bvh", range = dir_ / "range.bvh";
    LoadRun run = load("--export " + q(db_) + " 1 " + q(whole), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out, "exported clip 1, 30 frames, to " + whole.string() + "\n");
    EXPECT_EQ(file_bytes(whole), sql_export(db_, "1", dir_ / "sql-whole.bvh"));
    run = load("--quiet --export " + q(db_) + " 1 4 9 " + q(range), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(file_bytes(range), sql_export(db_, "1, 4, 9", dir_ / "sql-range.bvh"));
    EXPECT_NE(file_bytes(range).find("\nFrames: 6\n"), std::string::npos);
    run = load("--export " + q(db_) + " 1 4 9 -", dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out, file_bytes(range));  // to standard output, nothing else said there
    // Imported into a new database, it stores the same values.
    const LoadRun again = load(q(dir_ / "again.db") + " " + q(whole), dir_);
    EXPECT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(sql(dir_ / "again.db", "SELECT group_concat(hex(channels), ',') FROM frames"),
              sql(db_, "SELECT group_concat(hex(channels), ',') FROM frames"));
}

TEST_F(LoaderTest, ExportFailuresSayWhyAndLeaveNoFile) {
    clip("a.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1});
    ASSERT_EQ(load(q(db_) + " " + q(dir_ / "in"), dir_).status, 0);
    const fs::path out = dir_ / "out.bvh";
    LoadRun run = load("--export " + q(db_) + " 7 " + q(out), dir_);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(run.err, "posesketch-load: no clip 7 in this database\n");
    run = load("--export " + q(db_) + " 1 5 10 " + q(out), dir_);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(run.err, "posesketch-load: frame 10 is outside clip 1 ('a'), whose frames are 0 to 9\n");
    run = load("--export " + q(db_) + " 1 6 5 " + q(out), dir_);
    EXPECT_EQ(run.err, "posesketch-load: first frame 6 is after last frame 5\n");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(dir_ / "out.bvh.partial"));
    // A database that is not there is not made.
    run = load("--export " + q(dir_ / "nothing.db") + " 1 " + q(out), dir_);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(run.err.rfind("posesketch-load: ", 0), 0u) << run.err;
    EXPECT_FALSE(fs::exists(dir_ / "nothing.db"));
    for (const std::string& args : {std::string("--export db.db 1"), std::string("--export db.db x out.bvh"),
                                   std::string("--export db.db 1 2 out.bvh"), std::string("--export --replace db.db 1 o.bvh")}) {
        const LoadRun usage = load(args, dir_);
        EXPECT_EQ(usage.status, 2) << args;
        EXPECT_NE(usage.err.find("--export"), std::string::npos) << args << ": " << usage.err;
    }
}

TEST_F(LoaderTest, CommandLineMistakesExitWithUsage) {
    for (const std::string& args : {std::string(""), std::string("--jobs x db.db a.bvh"), std::string("--up w db.db a.bvh"),
                                   std::string("--frobnicate db.db a.bvh"), std::string("db.db"),
                                   std::string("--jobs")}) {
        const LoadRun run = load(args, dir_);
        EXPECT_EQ(run.status, 2) << args;
        EXPECT_NE(run.err.find("usage: posesketch-load"), std::string::npos) << args << ": " << run.err;
    }
    const LoadRun help = load("--help", dir_);
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.out.find("--jobs N"), std::string::npos);
    const LoadRun version_run = load("--version", dir_);
    EXPECT_EQ(version_run.status, 0) << version_run.err;
    EXPECT_EQ(version_run.out, std::string("posesketch-load ") + version() + " (SQLite " + sqlite3_libversion() + ")\n");
}

TEST_F(LoaderTest, SchemaOfAnotherVersionStopsTheRun) {
    const fs::path path = clip("a.bvh", {});
    ASSERT_EQ(load(q(db_) + " " + q(path), dir_).status, 0);
    sql(db_, "UPDATE posesketch_meta SET value = 9 WHERE key = 'schema_version'");
    const LoadRun run = load(q(db_) + " " + q(path), dir_);
    EXPECT_EQ(run.status, 1);
    EXPECT_EQ(run.err, "posesketch-load: " + db_.string() + ": database schema version 9, this posesketch reads version 4\n");
    // Version 3 (no clip_warnings) is upgraded in place.
    sql(db_, "UPDATE posesketch_meta SET value = 3 WHERE key = 'schema_version'; DROP TABLE clip_warnings");
    const LoadRun upgraded = load(q(db_) + " " + q(clip("b.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 4})), dir_);
    EXPECT_EQ(upgraded.status, 0) << upgraded.err;
    EXPECT_EQ(sql(db_, "SELECT value FROM posesketch_meta WHERE key = 'schema_version'"), "4");
    EXPECT_EQ(sql(db_, "SELECT count(*) FROM clips"), "2");
}

// What must hold of a database whatever happened to the processes that
// wrote it: SQLite's own check, and every clip whole (as many frames,
// vectors and keys as it says, segments covering its frames) with nothing
// left of a clip that is not there. Empty when all holds.
std::string inconsistencies(const fs::path& db) {
    std::string problems;
    const std::string integrity = sql(db, "PRAGMA integrity_check");
    if (integrity != "ok") problems += "integrity_check: " + integrity + "\n";
    // The schema is created whole or not at all (a loader killed before it
    // committed leaves an empty database).
    const std::string tables = sql(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name IN "
                                       "('posesketch_meta', 'clips', 'skeletons', 'joints', 'frames', "
                                       "'frame_vectors', 'frame_keys', 'segments', 'parts', 'bones')");
    if (tables == "0") return problems;
    if (tables != "10") return problems + "a schema of " + tables + " tables\n";
    const char* checks[] = {
        "SELECT 'clip ' || c.clip_id || ' has ' || (SELECT count(*) FROM frames f WHERE f.clip_id = c.clip_id) || "
        "' frames of ' || c.frame_count FROM clips c WHERE c.frame_count <> (SELECT count(*) FROM frames f WHERE f.clip_id = c.clip_id)",
        "SELECT 'clip ' || c.clip_id || ' lacks vectors or keys' FROM clips c JOIN skeletons k USING (skeleton_id) WHERE k.indexed AND "
        "(c.frame_count <> (SELECT count(*) FROM frame_vectors v WHERE v.clip_id = c.clip_id) OR "
        "c.frame_count <> (SELECT count(*) FROM frame_keys v WHERE v.clip_id = c.clip_id))",
        "SELECT 'clip ' || c.clip_id || ' part ' || p.part || ' segments cover ' || "
        "(SELECT coalesce(sum(end_frame - start_frame + 1), 0) FROM segments s WHERE s.clip_id = c.clip_id AND s.part = p.part) || "
        "' frames' FROM clips c JOIN skeletons k USING (skeleton_id), parts p WHERE k.indexed AND c.frame_count <> "
        "(SELECT coalesce(sum(end_frame - start_frame + 1), 0) FROM segments s WHERE s.clip_id = c.clip_id AND s.part = p.part)",
        "SELECT 'rows of a clip that is not there: ' || count(*) FROM (SELECT clip_id FROM frames UNION ALL SELECT clip_id "
        "FROM frame_vectors UNION ALL SELECT clip_id FROM frame_keys UNION ALL SELECT clip_id FROM segments "
        "UNION ALL SELECT clip_id FROM clip_warnings) "
        "WHERE clip_id NOT IN (SELECT clip_id FROM clips) HAVING count(*) > 0",
        "SELECT 'content imported twice: ' || sha256 FROM clips GROUP BY sha256 HAVING count(*) > 1",
    };
    for (const char* check : checks) {
        const std::string found = sql(db, check);
        if (!found.empty()) problems += found + "\n";
    }
    return problems;
}

// The "imported I, skipped S, failed F" of a loader's summary.
std::array<long, 3> summary_counts(const std::string& out) {
    std::array<long, 3> counts{-1, -1, -1};
    const auto at = out.find("imported ");
    if (at != std::string::npos)
        std::sscanf(out.c_str() + at, "imported %ld, skipped %ld, failed %ld", &counts[0], &counts[1], &counts[2]);
    return counts;
}

struct ParallelRuns {
    std::vector<int> status;
    std::vector<std::string> out, err;
};

// Starts every command at once (a shell's background jobs) and waits for all.
ParallelRuns run_at_once(const std::vector<std::string>& commands, const fs::path& dir) {
    std::ostringstream script;
    for (std::size_t i = 0; i < commands.size(); ++i)
        script << "( " << commands[i] << " > " << q(dir / ("out" + std::to_string(i))) << " 2> "
               << q(dir / ("err" + std::to_string(i))) << "; echo $? > " << q(dir / ("status" + std::to_string(i)))
               << " ) &\n";
    script << "wait\n";
    write_text(dir / "parallel.sh", script.str());
    run_command("timeout 600 sh " + q(dir / "parallel.sh"), nullptr);
    ParallelRuns runs;
    for (std::size_t i = 0; i < commands.size(); ++i) {
        const std::string status = file_bytes(dir / ("status" + std::to_string(i)));
        runs.status.push_back(status.empty() ? -1 : std::atoi(status.c_str()));
        runs.out.push_back(file_bytes(dir / ("out" + std::to_string(i))));
        runs.err.push_back(file_bytes(dir / ("err" + std::to_string(i))));
    }
    return runs;
}

// N loaders at once on one database, a new one and then one that already
// holds clips, with readers searching meanwhile: every file is imported
// exactly once, by one of them, and no loader or reader fails. (A deferred
// BEGIN failed hundreds of files with "database is locked", and on a new file
// one loader failed whole on the schema.)
TEST_F(LoaderTest, ConcurrentLoadersImportEveryFileExactlyOnce) {
    constexpr int kLoaders = 4;
    constexpr int kFiles = 30;
    for (int i = 0; i < kFiles; ++i) clip("first/c" + std::to_string(i) + ".bvh", ClipSpec{40 + 13 * i, 1.0 / 30, 6, 1.0, i});
    for (int i = 0; i < kFiles; ++i)
        clip("second/d" + std::to_string(i) + ".bvh", ClipSpec{40 + 11 * i, 1.0 / 30, 6, 1.0, 100 + i});
    const std::string loader = shell_quote(loader_path().string());
    const char* jobs[kLoaders] = {"--jobs 0", "--jobs 1", "--jobs 2", "--jobs 1"};

    // A new database: every loader creates or finds the schema.
    std::vector<std::string> commands;
    for (int n = 0; n < kLoaders; ++n) commands.push_back(loader + " " + jobs[n] + " " + q(db_) + " " + q(dir_ / "in" / "first"));
    ParallelRuns runs = run_at_once(commands, dir_);
    long imported = 0, skipped = 0;
    for (int n = 0; n < kLoaders; ++n) {
        EXPECT_EQ(runs.status[n], 0) << "loader " << n << ": " << runs.err[n];
        EXPECT_EQ(runs.err[n].find("locked"), std::string::npos) << runs.err[n];
        const auto counts = summary_counts(runs.out[n]);
        EXPECT_EQ(counts[2], 0) << runs.out[n];
        imported += counts[0];
        skipped += counts[1];
    }
    EXPECT_EQ(imported, kFiles);
    EXPECT_EQ(skipped, (kLoaders - 1) * kFiles);
    EXPECT_EQ(sql(db_, "SELECT count(*) || ' ' || count(DISTINCT sha256) FROM clips"), "30 30");
    EXPECT_EQ(inconsistencies(db_), "");

    // The same database, now with clips, new files and old ones together,
    // in other orders; two readers search all the while.
    commands.clear();
    for (int n = 0; n < kLoaders; ++n)
        commands.push_back(loader + " " + jobs[n] + " " + q(db_) + " " + (n % 2 ? q(dir_ / "in" / "second") + " " + q(dir_ / "in" / "first")
                                                                                : q(dir_ / "in")));
    const std::string search = "SELECT count(*) FROM sketch_search('{\"pelvis\": [0, 0], \"neck\": [0, 1], \"head\": [0, 2]}', "
                               "'{\"limit\": 100000}')";
    for (int r = 0; r < 2; ++r)
        commands.push_back("for i in $(seq 40); do " + extension_host_prefix() + "sqlite3 " + q(db_) + " " +
                           shell_quote(".timeout 10000") + " " +
                           shell_quote(".load " + (build_dir() / "posesketch").string()) + " " + shell_quote(search) +
                           " || echo reader failed; done");
    runs = run_at_once(commands, dir_);
    imported = skipped = 0;
    for (int n = 0; n < kLoaders; ++n) {
        EXPECT_EQ(runs.status[n], 0) << "loader " << n << ": " << runs.err[n];
        const auto counts = summary_counts(runs.out[n]);
        EXPECT_EQ(counts[2], 0) << runs.out[n];
        imported += counts[0];
        skipped += counts[1];
    }
    EXPECT_EQ(imported, kFiles);
    EXPECT_EQ(skipped, kLoaders * 2 * kFiles - kFiles);
    for (int r = kLoaders; r < kLoaders + 2; ++r) {
        EXPECT_EQ(runs.err[r], "") << "reader " << r;
        // Each search saw one committed state: as many results as before or more.
        std::istringstream lines(runs.out[r]);
        long previous = 0, count = 0, searches = 0;
        std::string line;
        while (std::getline(lines, line)) {
            ASSERT_NE(line, "reader failed");
            count = std::stol(line);
            EXPECT_GE(count, previous) << runs.out[r];
            previous = count;
            ++searches;
        }
        EXPECT_EQ(searches, 40);
    }
    EXPECT_EQ(sql(db_, "SELECT count(*) || ' ' || count(DISTINCT sha256) FROM clips"), "60 60");
    EXPECT_EQ(inconsistencies(db_), "");
}

// Killed (SIGKILL) at any moment of an import, a loader leaves a database
// that holds whole clips only, and the next run imports the rest.
TEST_F(LoaderTest, KilledLoadersLoseNothingButTheFileBeingWritten) {
    constexpr int kFiles = 24;
    for (int i = 0; i < kFiles; ++i) clip("c" + std::to_string(i) + ".bvh", ClipSpec{1500 + 50 * i, 1.0 / 120, 6, 1.0, i});
    const std::string command = shell_quote(loader_path().string()) + " --jobs 2 " + q(db_) + " " + q(dir_ / "in");
    int kills = 0;
    long clips = 0;
    for (int round = 0; round < 8; ++round) {
        // Killed after 40..320 ms: at the schema, mid-file, between files, at a checkpoint.
        const int delay_ms = 40 + 40 * round;
        std::string out;
        run_command("(" + command + " > /dev/null 2>&1 & pid=$!; sleep " + std::to_string(delay_ms / 1000.0) +
                        "; kill -9 $pid 2>/dev/null && echo killed; wait $pid)",
                    &out);
        if (out.find("killed") != std::string::npos) ++kills;
        if (!fs::exists(db_)) continue;
        EXPECT_EQ(inconsistencies(db_), "") << "after the kill of round " << round;
        const bool schema = sql(db_, "SELECT count(*) FROM sqlite_schema WHERE name = 'clips'") == "1";
        const long now = schema ? std::stol(sql(db_, "SELECT count(*) FROM clips")) : 0;
        EXPECT_GE(now, clips);
        clips = now;
    }
    EXPECT_GE(kills, 4) << "the loader finished before most kills; the test checks little";
    const LoadRun last = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(last.status, 0) << last.err;
    EXPECT_EQ(sql(db_, "SELECT count(*) FROM clips"), std::to_string(kFiles));
    EXPECT_EQ(inconsistencies(db_), "");
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A database that does not exist yet is built beside its name and renamed
// into place with its first file in (loader/new_database_file.h): it ends up
// in WAL mode, with nothing else left in its directory, and with the bytes the
// usual path writes into an empty file, but for the header's count of
// rollback-journal commits (file change counter, and the version-valid-for
// number that repeats it: offsets 24 and 92).
TEST_F(LoaderTest, ANewDatabaseArrivesWholeInWalModeWithWhatTheUsualPathWrites) {
    clip("a.bvh", ClipSpec{300, 1.0 / 30, 6, 1.0, 1});
    clip("b.bvh", ClipSpec{200, 1.0 / 30, 6, 1.0, 2});
    const LoadRun run = load("--jobs 2 " + q(db_) + " " + q(dir_ / "in"), dir_);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out.rfind("imported 2, skipped 0, failed 0 (500 frames, ", 0), 0u) << run.out;
    EXPECT_EQ(names_in(db_.parent_path()), std::vector<std::string>{"clips.db"});
    EXPECT_EQ(sql(db_, "PRAGMA journal_mode"), "wal");
    EXPECT_EQ(sql(db_, "PRAGMA page_size"), "16384");
    EXPECT_EQ(inconsistencies(db_), "");

    // An empty file is a database already (SQLite's empty one): the usual
    // path, WAL from the start.
    const fs::path usual = dir_ / "usual" / "clips.db";
    fs::create_directories(usual.parent_path());
    write_text(usual, "");
    ASSERT_EQ(load("--jobs 2 " + q(usual) + " " + q(dir_ / "in"), dir_).status, 0);
    std::string dump, usual_dump;
    run_command("sqlite3 " + q(db_) + " .dump", &dump);
    run_command("sqlite3 " + q(usual) + " .dump", &usual_dump);
    EXPECT_GT(dump.size(), 10000u);
    EXPECT_TRUE(dump == usual_dump) << "the two paths wrote different rows";
    std::string bytes = file_bytes(db_), usual_bytes = file_bytes(usual);
    ASSERT_EQ(bytes.size(), usual_bytes.size());
    for (std::string* b : {&bytes, &usual_bytes}) {
        b->replace(24, 4, 4, '\0');
        b->replace(92, 4, 4, '\0');
    }
    std::size_t first_difference = 0;
    while (first_difference < bytes.size() && bytes[first_difference] == usual_bytes[first_difference]) ++first_difference;
    EXPECT_EQ(first_difference, bytes.size()) << "the files differ from byte " << first_difference;
}

TEST_F(LoaderTest, ABadFirstFileOfANewDatabaseIsReportedOnceAndTheRestImported) {
    ClipSpec broken;
    broken.broken_frame = 3;
    const GeneratedClip generated = make_clip(broken);
    write_text(dir_ / "in" / "1.bvh", generated.text);
    clip("2.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 2});
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(run.status, 1);
    const std::string bad_line = (dir_ / "in" / "1.bvh").string() + ":" + std::to_string(generated.header_lines + 4) +
                                 ": expected a number in frame row, found '1.5x'\n";
    EXPECT_EQ(run.err, bad_line);
    EXPECT_EQ(run.out.rfind("imported 1, skipped 0, failed 1 (10 frames, ", 0), 0u) << run.out;
    EXPECT_EQ(sql(db_, "SELECT group_concat(name) FROM clips"), "2");
    EXPECT_EQ(names_in(db_.parent_path()), std::vector<std::string>{"clips.db"});
    EXPECT_EQ(inconsistencies(db_), "");
}

// Killed while its first file is going in, a loader leaves no database under
// the name asked for (only its side file), and the next run makes it (and
// removes that side file).
TEST_F(LoaderTest, AKilledFirstImportLeavesNoDatabaseUnderItsName) {
    clip("long.bvh", ClipSpec{40000, 1.0 / 120, 6, 1.0, 7});
    const std::string side = db_.string() + ".new-";
    std::string out;
    // Killed once its side file has been there 50 ms (the schema is in, the
    // clip on its way): a shell job whose process id names the side file.
    run_command("(" + shell_quote(loader_path().string()) + " " + q(db_) + " " + q(dir_ / "in") +
                    " > /dev/null 2>&1 & pid=$!; i=0; while [ ! -e " + q(side) + "$pid ] && [ $i -lt 2000 ]; do "
                    "sleep 0.005; i=$((i+1)); done; sleep 0.05; kill -9 $pid 2>/dev/null && echo killed; wait $pid)",
                &out);
    ASSERT_NE(out.find("killed"), std::string::npos) << "the loader finished first; the test checks nothing";
    EXPECT_FALSE(fs::exists(db_));
    const std::vector<std::string> left = names_in(db_.parent_path());
    ASSERT_FALSE(left.empty());
    EXPECT_EQ(left.front().rfind("clips.db.new-", 0), 0u) << left.front();

    // The next run makes it, and removes the side file the killed one left.
    const LoadRun run = load(q(db_) + " " + q(dir_ / "in"), dir_);
    EXPECT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(sql(db_, "SELECT frame_count FROM clips"), "40000");
    EXPECT_EQ(inconsistencies(db_), "");
    EXPECT_EQ(names_in(db_.parent_path()), std::vector<std::string>{"clips.db"});
}

// A database made under the name while the loader builds its side file (a
// shell opened it, say) is not replaced: the loader drops its side file and
// imports the file again, into that database, reporting it once.
TEST_F(LoaderTest, ADatabaseMadeMeanwhileIsNotReplacedAndGetsTheFile) {
    clip("long.bvh", ClipSpec{40000, 1.0 / 120, 6, 1.0, 8});
    const std::string side = db_.string() + ".new-";
    std::string out;
    run_command("(" + shell_quote(loader_path().string()) + " " + q(db_) + " " + q(dir_ / "in") + " > " +
                    q(dir_ / "load.out") + " 2>&1 & pid=$!; i=0; while [ ! -e " + q(side) +
                    "$pid ] && [ $i -lt 2000 ]; do sleep 0.005; i=$((i+1)); done; "
                    "sqlite3 " + q(db_) + " 'PRAGMA journal_mode = WAL; CREATE TABLE notes(x); INSERT INTO notes VALUES (42)'"
                    " > /dev/null && kill -0 $pid 2>/dev/null && echo still running; wait $pid; echo status $?)",
                &out);
    ASSERT_NE(out.find("still running"), std::string::npos) << "the loader finished first; the test checks nothing";
    EXPECT_NE(out.find("status 0"), std::string::npos) << out;
    const std::string loaded = file_bytes(dir_ / "load.out");
    EXPECT_EQ(loaded.rfind("imported 1, skipped 0, failed 0 (40000 frames, ", 0), 0u) << loaded;
    EXPECT_EQ(sql(db_, "SELECT x FROM notes"), "42");
    EXPECT_EQ(sql(db_, "SELECT frame_count FROM clips"), "40000");
    EXPECT_EQ(names_in(db_.parent_path()), std::vector<std::string>{"clips.db"});
    EXPECT_EQ(inconsistencies(db_), "");
}

// The tables depend on the files and their order only: any number of parser
// threads gives the same database file, byte for byte.
TEST_F(LoaderTest, ParserThreadsGiveTheSameDatabaseFile) {
    for (int i = 0; i < 7; ++i) {
        ClipSpec spec;
        spec.frames = 200 + 97 * i;
        spec.seed = i;
        spec.digits = 6 + i % 4;
        spec.legs = i != 4;
        spec.broken_frame = i == 6 ? 150 : -1;
        clip("c" + std::to_string(i) + ".bvh", spec);
    }
    // Two files whose content is already in the batch.
    fs::copy_file(dir_ / "in" / "c1.bvh", dir_ / "in" / "c7.bvh");
    fs::copy_file(dir_ / "in" / "c3.bvh", dir_ / "in" / "c8.bvh");
    std::string dumps[3];
    std::string bytes[3];
    for (int jobs = 0; jobs < 3; ++jobs) {
        const fs::path db = dir_ / ("jobs" + std::to_string(jobs) + ".db");
        const LoadRun run = load("--jobs " + std::to_string(jobs) + " " + q(db) + " " + q(dir_ / "in"), dir_);
        EXPECT_EQ(run.status, 1) << run.err;  // c6 is broken
        EXPECT_EQ(run.out.rfind("imported 6, skipped 2, failed 1 (", 0), 0u) << jobs << ": " << run.out;
        run_command("sqlite3 " + q(db) + " .dump", &dumps[jobs]);
        sql(db, "PRAGMA wal_checkpoint(TRUNCATE)");
        bytes[jobs] = file_bytes(db);
    }
    EXPECT_GT(dumps[0].size(), 10000u);
    EXPECT_EQ(dumps[1], dumps[0]);
    EXPECT_EQ(dumps[2], dumps[0]);
    EXPECT_TRUE(bytes[1] == bytes[0]) << "jobs 1 and 0 differ";
    EXPECT_TRUE(bytes[2] == bytes[0]) << "jobs 2 and 0 differ";
}

}  // namespace
}  // namespace posesketch
