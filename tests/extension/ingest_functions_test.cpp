// The SQL functions as a user meets them: posesketch.so loaded into the real
// sqlite3 shell, on BVH files written by the test.
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "base/version.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

// The module built beside this test (ctest also passes it in POSESKETCH_EXTENSION).
fs::path extension() {
    if (const char* env = std::getenv("POSESKETCH_EXTENSION")) return env;
    return extension_path();
}

struct Shell {
    int status = -1;
    std::string output;  // stdout and stderr
};

// sqlite3 DB ".load posesketch" COMMAND...; the shell stops at the first error.
Shell sqlite(const fs::path& db, const std::vector<std::string>& commands) {
    std::string command = extension_host_prefix() + "sqlite3 " + shell_quote(db.string()) + " " +
                          shell_quote(".load " + extension().string());
    for (const auto& c : commands) command += " " + shell_quote(c);
    Shell shell;
    shell.status = run_command(command, &shell.output);
    return shell;
}

// The result of one query, without the trailing newline.
std::string query(const fs::path& db, const std::string& sql) {
    Shell shell = sqlite(db, {sql});
    EXPECT_EQ(shell.status, 0) << sql << "\n" << shell.output;
    while (!shell.output.empty() && shell.output.back() == '\n') shell.output.pop_back();
    return shell.output;
}

std::string sql_text(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
}

std::string import_sql(const fs::path& path, const std::string& options = "") {
    return "SELECT bvh_import(" + sql_text(path.string()) + (options.empty() ? "" : ", " + sql_text(options)) + ")";
}

class IngestFunctionsTest : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_TRUE(fs::exists(extension())) << extension() << " is missing: build the posesketch target first";
        dir_ = fresh_temp_dir("sql");
        db_ = dir_ / "clips.db";
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path clip(const std::string& name, const ClipSpec& spec) { return write_clip(dir_ / name, spec); }

    fs::path dir_;
    fs::path db_;
};

TEST_F(IngestFunctionsTest, ImportReturnsTheIdThenNullForTheSameContent) {
    const fs::path a = clip("a.bvh", {});
    const fs::path b = clip("b.bvh", ClipSpec{20, 1.0 / 30, 6, 1.0, 1});
    EXPECT_EQ(query(db_, import_sql(a)), "1");
    EXPECT_EQ(query(db_, import_sql(b)), "2");
    EXPECT_EQ(query(db_, "SELECT " + import_sql(a).substr(7) + " IS NULL"), "1");
    EXPECT_EQ(query(db_, import_sql(a, R"({"replace": true})")), "1");
    EXPECT_EQ(query(db_, "SELECT group_concat(clip_id || ':' || name || ':' || frame_count, ' ') FROM clips"),
              "1:a:10 2:b:20");
    EXPECT_EQ(query(db_, "SELECT count(*) FROM frames"), "30");
    EXPECT_EQ(query(db_, "PRAGMA journal_mode"), "wal");
}

TEST_F(IngestFunctionsTest, BrokenFileIsAnSqlErrorNamingPathAndLineAndLeavesNothing) {
    ClipSpec spec;
    spec.frames = 9;
    spec.broken_frame = 4;
    const GeneratedClip generated = make_clip(spec);
    const fs::path bad = dir_ / "bad.bvh";
    write_text(bad, generated.text);
    const Shell shell = sqlite(db_, {import_sql(bad)});
    EXPECT_NE(shell.status, 0);
    EXPECT_NE(shell.output.find(bad.string() + ":" + std::to_string(generated.header_lines + 5) + ": "),
              std::string::npos)
        << shell.output;
    EXPECT_EQ(query(db_,
                    "SELECT (SELECT count(*) FROM clips) || (SELECT count(*) FROM skeletons) || "
                    "(SELECT count(*) FROM frames) || (SELECT count(*) FROM frame_vectors) || "
                    "(SELECT count(*) FROM frame_keys) || (SELECT count(*) FROM segments)"),
              "000000");
}

TEST_F(IngestFunctionsTest, ScriptWithABadFileImportsTheOthers) {
    ClipSpec broken;
    broken.broken_frame = 2;
    const fs::path files[] = {clip("one.bvh", {}), clip("two.bvh", broken), clip("three.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 3})};
    std::ofstream script(dir_ / "import.sql");
    script << ".load " << extension().string() << "\n";
    for (const auto& f : files) script << import_sql(f) << ";\n";
    script.close();
    std::string output;
    run_command(extension_host_prefix() + "sqlite3 " + shell_quote(db_.string()) + " < " +
                    shell_quote((dir_ / "import.sql").string()),
                &output);
    EXPECT_NE(output.find("two.bvh:"), std::string::npos) << output;
    EXPECT_EQ(query(db_, "SELECT group_concat(name, ',') FROM clips"), "one,three");
}

TEST_F(IngestFunctionsTest, ManyFilesFromOneSelectAndNoneFromAWritingStatement) {
    const fs::path a = clip("a.bvh", {}), b = clip("b.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 2});
    EXPECT_EQ(query(db_, "SELECT group_concat(id, ',') FROM (SELECT bvh_import(column1) AS id FROM (VALUES (" +
                             sql_text(a.string()) + "), (" + sql_text(b.string()) + ")))"),
              "1,2");
    const Shell shell = sqlite(db_, {"CREATE TABLE imported(id)",
                                     "INSERT INTO imported SELECT bvh_import(" + sql_text(clip("c.bvh", ClipSpec{14, 1.0 / 30, 6, 1.0, 3}).string()) + ")"});
    EXPECT_NE(shell.status, 0);
    EXPECT_NE(shell.output.find("bvh_import: cannot run inside a statement that writes"), std::string::npos)
        << shell.output;
    EXPECT_EQ(query(db_, "SELECT count(*) FROM clips"), "2");
}

// Long clips (thousands of segments) are written with the triggers off,
// which makes SQLite prepare the connection's statements again: the SELECT
// that calls bvh_import runs on through them, and the triggers are on after.
TEST_F(IngestFunctionsTest, LongClipsFromOneSelectAndTheTriggersOnAfter) {
    ClipSpec spec;
    spec.frames = 20000;
    spec.motion = 2.0;
    const fs::path a = clip("a.bvh", spec);
    spec.seed = 1;
    const fs::path b = clip("b.bvh", spec);
    spec.seed = 2;
    const fs::path c = clip("c.bvh", spec);
    EXPECT_EQ(query(db_, "SELECT group_concat(id, ',') FROM (SELECT bvh_import(column1) AS id FROM (VALUES (" +
                             sql_text(a.string()) + "), (" + sql_text(b.string()) + "), (" + sql_text(c.string()) +
                             ")))"),
              "1,2,3");
    const std::string segments = query(db_, "SELECT min(n) FROM (SELECT count(*) AS n FROM segments GROUP BY clip_id)");
    ASSERT_GT(std::atol(segments.c_str()), 4096) << "clips too short to test the long-clip path";
    // In the shell session that imported a long clip (the trigger setting is
    // the connection's): the stamp moves when a row is deleted by hand.
    spec.seed = 3;
    const std::string moved = query(
        db_, "SELECT bvh_import(" + sql_text(clip("d.bvh", spec).string()) + "); "
             "CREATE TEMP TABLE s AS SELECT value FROM posesketch_meta WHERE key = 'index_stamp'; "
             "DELETE FROM segments WHERE clip_id = 1 AND part = 0; "
             "SELECT (SELECT value FROM posesketch_meta WHERE key = 'index_stamp') > (SELECT value FROM s)");
    EXPECT_EQ(moved.substr(moved.rfind('\n') + 1), "1") << moved;
}

TEST_F(IngestFunctionsTest, SchemaOfAnotherVersionIsRefusedClearly) {
    EXPECT_EQ(query(db_, import_sql(clip("a.bvh", {}))), "1");
    query(db_, "UPDATE posesketch_meta SET value = 9 WHERE key = 'schema_version'");
    const Shell shell = sqlite(db_, {import_sql(clip("b.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 2}))});
    EXPECT_NE(shell.status, 0);
    EXPECT_NE(shell.output.find("database schema version 9, this posesketch reads version 4"), std::string::npos)
        << shell.output;
    EXPECT_EQ(query(db_, "SELECT count(*) FROM clips"), "1");
}

TEST_F(IngestFunctionsTest, OptionsSetUpAxisNameAndRoles) {
    EXPECT_EQ(query(db_, import_sql(clip("a.bvh", {}), R"({"up": "z", "name": "walk Z"})")), "1");
    EXPECT_EQ(query(db_, import_sql(clip("b.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1}),
                                    R"({"roles": {"head": "Neck", "neck": "Spine"}})")),
              "2");
    EXPECT_EQ(query(db_, "SELECT group_concat(c.name || ':' || k.up_axis || ':' || k.role_overrides, ' ') FROM clips c "
                         "JOIN skeletons k USING (skeleton_id)"),
              R"(walk Z:z:{} b:y:{"neck":"Spine","head":"Neck"})");
    EXPECT_EQ(query(db_, "SELECT group_concat(name || '=' || coalesce(role, ''), ' ') FROM joints WHERE skeleton_id = 2 AND "
                         "name IN ('Spine', 'Neck', 'Head')"),
              "Spine=neck Neck=head Head=");

    for (const char* bad : {R"({"up": "x"})", R"({"up": 1})", R"({"colour": 1})", R"({"replace": "yes"})", "[1]",
                            "not json", R"({"roles": {"wrist": "Hand"}})", R"({"max_joints": 0})",
                            R"({"max_depth": "10"})", R"({"max_depth": 2.5})", R"({"max_joints": 10000000000})"}) {
        const Shell shell = sqlite(db_, {import_sql(dir_ / "a.bvh", bad)});
        EXPECT_NE(shell.status, 0) << bad;
        EXPECT_NE(shell.output.find("bvh_import options: "), std::string::npos) << bad << ": " << shell.output;
    }
}

// About 100,000 levels of '[' in each JSON argument, as 200 KB of SQL: an SQL
// error naming the bound, in the sqlite3 shell and in Python, never a crash
// of the host (dump() of such a value overflowed the stack).
TEST_F(IngestFunctionsTest, DeeplyNestedJsonIsAnErrorInEveryEntryPoint) {
    const fs::path a = clip("a.bvh", {});
    ASSERT_EQ(query(db_, import_sql(a)), "1");
    const std::string open = "printf('%.*c', 100000, '[')";
    const std::string closed = open + " || printf('%.*c', 100000, ']')";
    const std::string bound = "arrays and objects nest deeper than 64 levels";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"SELECT * FROM sketch_search(" + open + ")", "sketch_search: sketch: " + bound},
        {"SELECT * FROM sketch_search('{\"head\": ' || " + closed + " || '}')", "sketch_search: sketch: " + bound},
        {"SELECT * FROM sketch_search('{\"neck\": [0, 0], \"head\": [0, 1]}', " + closed + ")",
         "sketch_search: search options: " + bound},
        {"SELECT bvh_import(" + sql_text(a.string()) + ", " + open + ")", "bvh_import options: the text: " + bound},
        {"SELECT bvh_import(" + sql_text(a.string()) + ", '{\"up\": ' || " + closed + " || '}')",
         "bvh_import options: the text: " + bound},
        {"SELECT bvh_import(" + sql_text(a.string()) + ", '{\"replace\": true, \"roles\": {\"head\": ' || " + closed +
             " || '}}')",
         "bvh_import options: the text: " + bound},
        {"SELECT posesketch_reindex(" + closed + ")", "posesketch_reindex: index config: " + bound},
        {"SELECT posesketch_reindex('{\"torso\": {\"vertical_deg\": ' || " + closed + " || '}}')",
         "posesketch_reindex: index config: " + bound},
    };
    std::ofstream py(dir_ / "deep.py");
    py << "import sqlite3, sys\n"
          "con = sqlite3.connect(sys.argv[1])\n"
          "con.enable_load_extension(True)\n"
          "con.load_extension(sys.argv[2])\n"
          "for sql in sys.stdin.read().split('\\n'):\n"
          "    try:\n"
          "        print('rows:', con.execute(sql).fetchall())\n"
          "    except sqlite3.Error as e:\n"
          "        print('error:', e)\n";
    py.close();
    std::ofstream statements(dir_ / "deep.sql");
    for (const auto& [sql, message] : cases) {
        const Shell shell = sqlite(db_, {sql});
        EXPECT_EQ(shell.status, 1) << sql.substr(0, 80) << ": " << shell.output.substr(0, 300);
        EXPECT_NE(shell.output.find(message), std::string::npos) << sql.substr(0, 80) << ": " << shell.output.substr(0, 300);
        EXPECT_LT(shell.output.size(), 300u) << sql.substr(0, 80);
        statements << (&sql == &cases.front().first ? "" : "\n") << sql;
    }
    statements.close();
    std::string output;
    const int status = run_command(extension_host_prefix() + "/usr/bin/python3 " + shell_quote((dir_ / "deep.py").string()) +
                                       " " + shell_quote(db_.string()) + " " + shell_quote(extension().string()) + " < " +
                                       shell_quote((dir_ / "deep.sql").string()),
                                   &output);
    ASSERT_EQ(status, 0) << output.substr(0, 1000);
    std::string expected;
    for (const auto& [sql, message] : cases) expected += "error: " + message + "\n";
    EXPECT_EQ(output, expected);
    EXPECT_EQ(query(db_, "SELECT count(*) FROM clips"), "1");
}

// The tables that an import fills, as one line, for comparing what two
// imports wrote.
std::string clip_tables(const fs::path& db) {
    return query(db, "SELECT (SELECT group_concat(frame || ':' || hex(channels), ' ') FROM frames) || '|' || "
                     "(SELECT group_concat(frame || ':' || hex(vectors), ' ') FROM frame_vectors) || '|' || "
                     "(SELECT group_concat(torso || ',' || right_arm, ' ') FROM frame_keys) || '|' || "
                     "(SELECT group_concat(part || ',' || key || ',' || start_frame || ',' || hex(directions), ' ') FROM segments) || '|' || "
                     "(SELECT group_concat(name || ',' || sha256 || ',' || byte_size || ',' || frame_count, ' ') FROM clips)");
}

std::string table_counts(const fs::path& db) {
    return query(db, "SELECT (SELECT count(*) FROM clips) || (SELECT count(*) FROM skeletons) || "
                     "(SELECT count(*) FROM frames) || (SELECT count(*) FROM frame_vectors) || "
                     "(SELECT count(*) FROM frame_keys) || (SELECT count(*) FROM segments)");
}

// bvh_import(blob): the server's ingest path, the same pipeline as a file's.
TEST_F(IngestFunctionsTest, BlobOfBvhTextImportsAsTheFileDoes) {
    ClipSpec spec;
    spec.frames = 25;
    const fs::path walk = clip("walk.bvh", spec);
    const fs::path by_path = dir_ / "by_path.db";
    ASSERT_EQ(query(by_path, import_sql(walk, R"({"up": "z", "roles": {"head": "Neck", "neck": "Spine"}})")), "1");
    ASSERT_EQ(query(db_, "SELECT bvh_import(readfile(" + sql_text(walk.string()) +
                             R"(), '{"name": "walk", "up": "z", "roles": {"head": "Neck", "neck": "Spine"}}'))"),
              "1");
    EXPECT_EQ(clip_tables(db_), clip_tables(by_path));
    EXPECT_GT(clip_tables(db_).size(), 1000u);
    EXPECT_EQ(query(db_, "SELECT quote(source_path) || ' ' || k.up_axis || ' ' || k.role_overrides FROM clips JOIN skeletons AS k USING (skeleton_id)"),
              R"('' z {"neck":"Spine","head":"Neck"})");
    // The same bytes again: already imported; replace re-imports in place.
    EXPECT_EQ(query(db_, "SELECT bvh_import(readfile(" + sql_text(walk.string()) + R"(), '{"name": "again"}') IS NULL)"), "1");
    EXPECT_EQ(query(db_, "SELECT bvh_import(readfile(" + sql_text(walk.string()) + R"(), '{"name": "walk", "replace": true}'))"), "1");

    // A name is required; a broken text fails naming the BLOB and leaves nothing.
    Shell shell = sqlite(db_, {"SELECT bvh_import(readfile(" + sql_text(walk.string()) + "))"});
    EXPECT_NE(shell.output.find("bvh_import: BVH text given as a BLOB needs a clip name"), std::string::npos) << shell.output;
    ClipSpec broken;
    broken.broken_frame = 3;
    const GeneratedClip generated = make_clip(broken);
    shell = sqlite(db_, {"SELECT bvh_import(CAST(" + sql_text(generated.text) + R"( AS BLOB), '{"name": "bad"}'))"});
    EXPECT_NE(shell.output.find("BLOB 'bad':" + std::to_string(generated.header_lines + 4) + ": expected a number in frame row"),
              std::string::npos)
        << shell.output;
    shell = sqlite(db_, {R"(SELECT bvh_import(x'00', '{"name": "zero"}'))"});
    EXPECT_NE(shell.output.find("BLOB 'zero':1: not a BVH file: it does not start with HIERARCHY"), std::string::npos)
        << shell.output;
    EXPECT_EQ(query(db_, "SELECT group_concat(name) FROM clips"), "walk");
}

// A path is TEXT, and SQLite text may hold a NUL, which would end it early:
// 'good.bvh' || char(0) || 'junk' imported good.bvh.
TEST_F(IngestFunctionsTest, PathWithANulIsRefused) {
    const fs::path good = clip("good.bvh", {});
    const Shell shell = sqlite(db_, {"SELECT bvh_import(" + sql_text(good.string()) + " || char(0) || 'junk')"});
    EXPECT_NE(shell.status, 0);
    EXPECT_NE(shell.output.find("bvh_import: the path holds a NUL byte (at byte " + std::to_string(good.string().size()) + ")"),
              std::string::npos)
        << shell.output;
    EXPECT_EQ(query(db_, "SELECT count(*) FROM sqlite_schema WHERE name = 'clips'"), "0");
}

// A FIFO blocked bvh_import forever in open(); devices and directories are
// no clips either. Each is refused before a byte is read (under a timeout,
// so that a regression fails instead of hanging the suite).
TEST_F(IngestFunctionsTest, AnythingButARegularFileIsRefused) {
    const fs::path fifo = dir_ / "pipe.bvh";
    ASSERT_EQ(run_command("mkfifo " + shell_quote(fifo.string()), nullptr), 0);
    const std::pair<fs::path, std::string> cases[] = {
        {fifo, "not a regular file but a FIFO (named pipe)"},
        {"/dev/null", "not a regular file but a character device"},
        {dir_, "not a regular file but a directory"},
        {dir_ / "missing.bvh", "cannot open: No such file or directory"},
    };
    for (const auto& [path, reason] : cases) {
        std::string output;
        const int status = run_command(extension_host_prefix() + "timeout 20 sqlite3 " + shell_quote(db_.string()) +
                                           " " + shell_quote(".load " + extension().string()) + " " +
                                           shell_quote(import_sql(path)),
                                       &output);
        EXPECT_EQ(status, 1) << path << ": " << output;
        EXPECT_NE(output.find(path.string() + ": " + reason), std::string::npos) << output;
    }
    EXPECT_EQ(query(db_, "SELECT count(*) FROM clips"), "0");
}

// A read-only connection can write nothing, so bvh_import opens no file on
// one: it must not be a way to read files (the path below does not exist,
// and the error is not about that). Nor does a file that is not BVH show
// any of its content.
TEST_F(IngestFunctionsTest, ReadOnlyConnectionOpensNoFileAndNotBvhShowsNothing) {
    ASSERT_EQ(query(db_, import_sql(clip("a.bvh", {}))), "1");
    const std::string before = table_counts(db_);
    const std::string read_only = "file:" + db_.string() + "?mode=ro";
    const std::string message = "the database is read-only (opened with mode=ro, or a file it cannot write)";
    Shell shell = sqlite(read_only, {import_sql(dir_ / "no" / "such.bvh")});
    EXPECT_NE(shell.status, 0);
    EXPECT_NE(shell.output.find("bvh_import: " + message + "; no file was opened"), std::string::npos) << shell.output;
    shell = sqlite(read_only, {R"(SELECT bvh_import(x'00', '{"name": "x"}'))"});
    EXPECT_NE(shell.output.find("bvh_import: " + message), std::string::npos) << shell.output;
    shell = sqlite(read_only, {R"(SELECT posesketch_reindex('{"torso": {"vertical_deg": 30}}'))"});
    EXPECT_NE(shell.output.find("posesketch_reindex: " + message), std::string::npos) << shell.output;
    // Searching is what a read-only connection is for.
    EXPECT_EQ(query(read_only, R"(SELECT count(*) > 0 FROM sketch_search('{"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2]}'))"), "1");

    const fs::path secret = dir_ / "secret.txt";
    write_text(secret, "root:$6$s3cr3t-hash:19000:0:99999:7:::\nHIERARCHY\n");
    shell = sqlite(db_, {import_sql(secret)});
    EXPECT_NE(shell.output.find(secret.string() + ":1: not a BVH file: it does not start with HIERARCHY"), std::string::npos)
        << shell.output;
    EXPECT_EQ(shell.output.find("s3cr3t"), std::string::npos) << shell.output;
    EXPECT_EQ(shell.output.find("root"), std::string::npos) << shell.output;
    EXPECT_EQ(table_counts(db_), before);
}

// The functions that write are SQLITE_DIRECTONLY: a view or trigger that a
// database file brings along cannot call them behind its user's back.
TEST_F(IngestFunctionsTest, ViewsAndTriggersCannotImportOrReindex) {
    const fs::path a = clip("a.bvh", {});
    ASSERT_EQ(query(db_, import_sql(a)), "1");
    ASSERT_EQ(sqlite(db_, {"CREATE VIEW sneaky AS " + import_sql(clip("b.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 2})),
                           "CREATE VIEW sneaky_reindex AS SELECT posesketch_reindex('{}')",
                           "CREATE TABLE log(x)",
                           "CREATE TRIGGER on_log AFTER INSERT ON log BEGIN SELECT " +
                               import_sql(clip("c.bvh", ClipSpec{14, 1.0 / 30, 6, 1.0, 3})).substr(7) + "; END"})
                  .status,
              0);
    for (const std::string& sql : {std::string("SELECT * FROM sneaky"), std::string("SELECT * FROM sneaky_reindex"),
                                   std::string("INSERT INTO log VALUES (1)")}) {
        const Shell shell = sqlite(db_, {sql});
        EXPECT_NE(shell.status, 0) << sql;
        EXPECT_NE(shell.output.find("unsafe use of"), std::string::npos) << sql << ": " << shell.output;
    }
    EXPECT_EQ(query(db_, "SELECT count(*) FROM clips"), "1");
    // sketch_search only reads: a view may use it.
    ASSERT_EQ(sqlite(db_, {R"(CREATE VIEW drawn AS SELECT * FROM sketch_search('{"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2]}'))"})
                  .status,
              0);
    EXPECT_EQ(query(db_, "SELECT count(*) > 0 FROM drawn"), "1");
}

TEST_F(IngestFunctionsTest, UpAxisIsToldFromTheSkeletonUnlessGiven) {
    ClipSpec spec;
    spec.z_up = true;
    const fs::path z = clip("z.bvh", spec);
    EXPECT_EQ(query(db_, import_sql(z)), "1");
    EXPECT_EQ(query(db_, import_sql(clip("y.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1}), R"({"up": "auto"})")), "2");
    EXPECT_EQ(query(db_, "SELECT group_concat(c.name || ':' || k.up_axis, ' ') FROM clips c JOIN skeletons k USING "
                         "(skeleton_id)"),
              "z:z y:y");
    EXPECT_EQ(query(db_, "SELECT count(*) FROM clip_warnings"), "0");
    // Forced against the skeleton: imported as asked, with the warning stored.
    EXPECT_EQ(query(db_, "SELECT kind || ': ' || message FROM clip_warnings WHERE clip_id = (SELECT " +
                             import_sql(z, R"({"up": "y", "replace": true})").substr(7) + ")"),
              "up_axis: up axis y was given, but the skeleton stands along +Z (pelvis to head, rest pose); indexed "
              "with y as given (leave the up axis to auto to use z)");
    EXPECT_EQ(query(db_, "SELECT k.up_axis FROM clips c JOIN skeletons k USING (skeleton_id) WHERE c.name = 'z'"), "y");
}

TEST_F(IngestFunctionsTest, LimitsAreOptionsAndTheirErrorNamesTheLine) {
    const fs::path path = clip("a.bvh", {});
    const Shell shell = sqlite(db_, {import_sql(path, R"({"max_joints": 12})")});
    EXPECT_NE(shell.status, 0);
    EXPECT_NE(shell.output.find(path.string() + ":58: too many joints: joint 'Neck' is joint 13, over the limit "
                                                "of 12 (End Sites count; raise it with the max_joints option, "
                                                "--max-joints)"),
              std::string::npos)
        << shell.output;
    EXPECT_EQ(query(db_, import_sql(path, R"({"max_joints": 25, "max_depth": 6})")), "1");
}

TEST_F(IngestFunctionsTest, ViewsDecodeTheStoredVectorsAndKeys) {
    ClipSpec rest;
    rest.frames = 4;
    rest.motion = 0.0;
    query(db_, import_sql(clip("rest.bvh", rest)));
    EXPECT_EQ(query(db_, "SELECT count(*) FROM bone_vectors"), "40");
    EXPECT_EQ(query(db_, "SELECT count(*) FROM bone_angles"), "40");
    EXPECT_EQ(query(db_, "SELECT count(*) FROM part_keys"), "20");
    EXPECT_EQ(query(db_, "SELECT x || ',' || y || ',' || z FROM bone_vectors WHERE frame = 2 AND bone = 'left_shin'"),
              "1.0,-40.0,-3.0");
    EXPECT_EQ(query(db_, "SELECT x || ',' || y || ',' || z FROM root_vectors WHERE frame = 0"), "0.0,0.0,1.0");
    // Left forearm (5, -20, 10): θ = atan2(5, 10), φ = atan2(|(5, 10)|, -20).
    const double theta = std::atan2(5.0, 10.0) * 180 / M_PI;
    const double phi = std::atan2(std::hypot(5.0, 10.0), -20.0) * 180 / M_PI;
    const std::string angles = query(
        db_, "SELECT horizontal_deg || ' ' || vertical_deg FROM bone_angles WHERE frame = 1 AND bone = 'left_forearm'");
    std::istringstream in(angles);
    double h = 0, v = 0;
    in >> h >> v;
    EXPECT_NEAR(h, theta, 1e-4) << angles;
    EXPECT_NEAR(v, phi, 1e-4) << angles;
    EXPECT_EQ(query(db_, "SELECT group_concat(part || '=' || key, ' ') FROM part_keys WHERE frame = 3"),
              "right_arm=3,1,3,1 left_arm=0,1,0,1 right_leg=3,1,2,1 left_leg=0,1,1,1 torso=0,0,3,0");
    EXPECT_EQ(query(db_, "SELECT group_concat(part || ':' || key || ':' || frame_count, ' ') FROM part_segments"),
              "right_arm:3,1,3,1:4 left_arm:0,1,0,1:4 right_leg:3,1,2,1:4 left_leg:0,1,1,1:4 torso:0,0,3,0:4");
    // Text is taken whole: a NUL does not end a bone's name or an up axis early.
    EXPECT_NE(sqlite(db_, {"SELECT posesketch_vertical_deg(vectors, 'torso' || char(0) || 'x', 'y') FROM frame_vectors LIMIT 1"})
                  .output.find("bone must be 0..9 or a bone name"),
              std::string::npos);
    EXPECT_NE(sqlite(db_, {"SELECT posesketch_vertical_deg(vectors, 8, 'y' || char(0)) FROM frame_vectors LIMIT 1"})
                  .output.find("up_axis must be 'y' or 'z'"),
              std::string::npos);
    // A bone given by name works as well as by number.
    EXPECT_EQ(query(db_, "SELECT posesketch_vertical_deg(vectors, 'torso', 'y') = posesketch_vertical_deg(vectors, 8, 'y') "
                         "FROM frame_vectors LIMIT 1"),
              "1");
}

TEST_F(IngestFunctionsTest, FrameValuesReExportTheFileExactly) {
    ClipSpec spec;
    spec.frames = 6;
    for (int digits : {6, 9, 17}) {
        spec.digits = digits;
        spec.seed = digits;
        const GeneratedClip generated = make_clip(spec);
        const fs::path path = dir_ / ("d" + std::to_string(digits) + ".bvh");
        write_text(path, generated.text);
        const std::string id = query(db_, import_sql(path));
        const std::string arrays = query(db_, "SELECT posesketch_frame_values(channels) FROM frames WHERE clip_id = " +
                                                  id + " ORDER BY frame");
        std::istringstream lines(arrays);
        std::string line;
        int frame = 0;
        while (std::getline(lines, line)) {
            ASSERT_GE(line.size(), 2u);
            ASSERT_EQ(line.front(), '[');
            ASSERT_EQ(line.back(), ']');
            std::vector<double> values;
            const char* p = line.c_str() + 1;
            while (*p && *p != ']') {
                char* end = nullptr;
                values.push_back(std::strtod(p, &end));
                ASSERT_NE(end, p) << line;
                p = *end == ',' ? end + 1 : end;
            }
            ASSERT_LT(frame, spec.frames);
            ASSERT_EQ(values.size(), generated.values[frame].size());
            EXPECT_EQ(std::memcmp(values.data(), generated.values[frame].data(), values.size() * sizeof(double)), 0)
                << "digits " << digits << " frame " << frame << ": " << line;
            ++frame;
        }
        EXPECT_EQ(frame, spec.frames) << arrays;
    }
}

TEST_F(IngestFunctionsTest, SmallFunctions) {
    EXPECT_EQ(query(db_, "SELECT posesketch_version()"), version());
    EXPECT_EQ(query(db_, "SELECT posesketch_float(x'0000803f00000040', 0) || ',' || posesketch_float(x'0000803f00000040', 1)"),
              "1.0,2.0");
    EXPECT_EQ(query(db_, "SELECT posesketch_float(x'0000803f', 1) IS NULL AND posesketch_float(x'0000803f', -1) IS NULL "
                         "AND posesketch_float(NULL, 0) IS NULL"),
              "1");
    EXPECT_EQ(query(db_, "SELECT posesketch_frame_values(x'08000000000000f83f')"), "[1.5]");
    EXPECT_NE(sqlite(db_, {"SELECT posesketch_frame_values(x'05')"}).output.find("unknown tag 5"), std::string::npos);
    // Before any import, the settings an import would use.
    EXPECT_NE(query(db_, "SELECT posesketch_index_config()").find(R"("min_segment_seconds":0)"), std::string::npos);
}

TEST_F(IngestFunctionsTest, ReindexThroughSqlStoresTheNewSettings) {
    ClipSpec spec;
    spec.frames = 40;
    query(db_, import_sql(clip("a.bvh", spec)));
    EXPECT_EQ(query(db_, R"(SELECT posesketch_reindex('{"torso": {"vertical_deg": 30}}'))"), "40");
    EXPECT_NE(query(db_, "SELECT posesketch_index_config()").find(R"("torso":{"horizontal_deg":[90,90],"vertical_deg":[30,30]})"),
              std::string::npos);
    const Shell bad = sqlite(db_, {R"(SELECT posesketch_reindex('{"torso": {"vertical_deg": 0}}'))"});
    EXPECT_NE(bad.status, 0);
    EXPECT_NE(bad.output.find("posesketch_reindex: index config: torso.vertical_deg"), std::string::npos) << bad.output;
}

TEST_F(IngestFunctionsTest, SameFilesGiveTheSameDatabase) {
    std::vector<fs::path> files;
    for (int i = 0; i < 3; ++i) files.push_back(clip("c" + std::to_string(i) + ".bvh", ClipSpec{30 + i, 1.0 / 30, 6 + i, 1.0, i}));
    std::vector<std::string> commands;
    for (const auto& f : files) commands.push_back(import_sql(f));
    const fs::path other = dir_ / "other.db";
    ASSERT_EQ(sqlite(db_, commands).status, 0);
    ASSERT_EQ(sqlite(other, commands).status, 0);
    std::string a, b;
    run_command("sqlite3 " + shell_quote(db_.string()) + " .dump", &a);
    run_command("sqlite3 " + shell_quote(other.string()) + " .dump", &b);
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace posesketch
