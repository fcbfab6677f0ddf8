// SegmentIndexCache on real database files: read once, read again exactly
// when the main database changed (another connection's commit, another
// process's, this connection's writes inside a transaction and their
// rollback), not for writes elsewhere; one index for every connection and
// thread of the process that reads the same committed state, never one with
// a connection's uncommitted rows; sketch_search's answers the same on every
// thread; a database made before the index stamp; errors for a missing
// schema and a broken row.
#include <sqlite3.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "database.h"
#include "segment_index_cache.h"
#include "sql_connection.h"
#include "statement.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

struct Connection {
    sqlite3* db = nullptr;
    explicit Connection(const fs::path& path) { EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK); }
    ~Connection() { sqlite3_close_v2(db); }
};

void add_segment(sqlite3* db, int part, std::int64_t key, std::int64_t clip, long start, long end) {
    Statement insert(db, "INSERT INTO segments VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    insert.bind(1, std::int64_t(part)).bind(2, key).bind(3, clip).bind(4, std::int64_t(start)).bind(5, std::int64_t(end));
    const std::vector<unsigned char> directions(4 * static_cast<std::size_t>(end - start + 1), 0);
    insert.bind_static_blob(6, directions.data(), directions.size());
    insert.run();
}

std::size_t segments_seen(SegmentIndexCache& cache) {
    AcquiredIndex acquired(cache);
    return cache.index().segment_count();
}

class SegmentIndexCacheTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = testing::fresh_temp_dir("s-segment-index-cache");
        path_ = dir_ / "index.db";
        Connection c(path_);
        ensure_schema(c.db);
        add_segment(c.db, 0, 5, 1, 0, 9);
        add_segment(c.db, 4, 7, 1, 0, 9);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path dir_, path_;
};

TEST_F(SegmentIndexCacheTest, ReadsAgainOnlyWhenTheMainDatabaseChanged) {
    Connection reader(path_), writer(path_);
    SegmentIndexCache cache(reader.db);
    EXPECT_EQ(segments_seen(cache), 2u);
    EXPECT_EQ(segments_seen(cache), 2u);
    EXPECT_EQ(cache.loads(), 1u);
    const auto first_generation = cache.generation();

    // Another connection commits (the file is in WAL mode, as the extension makes it).
    add_segment(writer.db, 1, 9, 2, 0, 3);
    EXPECT_EQ(segments_seen(cache), 3u);
    EXPECT_EQ(cache.loads(), 2u);
    EXPECT_NE(cache.generation(), first_generation);

    // Writes to another database of the connection leave main as it was.
    exec_sql(reader.db, "CREATE TEMP TABLE notes(x); INSERT INTO notes VALUES (1)");
    EXPECT_EQ(segments_seen(cache), 3u);
    EXPECT_EQ(cache.loads(), 2u);

    // This connection's own uncommitted writes are seen, and so is their rollback.
    exec_sql(reader.db, "BEGIN");
    add_segment(reader.db, 2, 11, 2, 0, 3);
    EXPECT_EQ(segments_seen(cache), 4u);
    EXPECT_EQ(segments_seen(cache), 4u);
    EXPECT_EQ(cache.loads(), 3u);
    exec_sql(reader.db, "ROLLBACK");
    EXPECT_EQ(segments_seen(cache), 3u);

    // And its own commits.
    add_segment(reader.db, 3, 13, 2, 0, 3);
    EXPECT_EQ(segments_seen(cache), 4u);
    const auto loads = cache.loads();
    EXPECT_EQ(segments_seen(cache), 4u);
    EXPECT_EQ(cache.loads(), loads);
}

TEST_F(SegmentIndexCacheTest, ASearchReadsOneSnapshot) {
    Connection reader(path_), writer(path_);
    SegmentIndexCache cache(reader.db);
    {
        AcquiredIndex acquired(cache);
        // A commit while the read transaction is open is not part of it...
        add_segment(writer.db, 1, 9, 2, 0, 3);
        Statement count(reader.db, "SELECT count(*) FROM segments");
        ASSERT_TRUE(count.step());
        EXPECT_EQ(count.column_int64(0), 2);
        count.reset();
        EXPECT_EQ(cache.index().segment_count(), 2u);
    }
    // ...though it did commit: the next search sees it.
    EXPECT_EQ(segments_seen(cache), 3u);
}

TEST_F(SegmentIndexCacheTest, SettingsComeWithTheIndex) {
    Connection reader(path_);
    SegmentIndexCache cache(reader.db);
    {
        AcquiredIndex acquired(cache);
        EXPECT_EQ(cache.config(), IndexConfig{});
    }
    IndexConfig other;
    other.polar_cap_deg = 12.0;
    write_index_config(reader.db, other);
    AcquiredIndex acquired(cache);
    EXPECT_EQ(cache.config(), other);
}

TEST_F(SegmentIndexCacheTest, BrokenRowsAndMissingSchemaAreErrors) {
    {
        Connection c(path_);
        add_segment(c.db, 7, 1, 3, 0, 1);
        SegmentIndexCache cache(c.db);
        try {
            AcquiredIndex acquired(cache);
            ADD_FAILURE() << "no error";
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()), "index is inconsistent: a segment of clip 3 has part 7; rebuild the index");
        }
        exec_sql(c.db, "DELETE FROM segments WHERE part = 7");
        // The failure left nothing behind: the next search reads the table again.
        EXPECT_EQ(segments_seen(cache), 2u);
    }
    Connection empty(dir_ / "empty.db");
    SegmentIndexCache cache(empty.db);
    EXPECT_THROW(AcquiredIndex acquired(cache), SchemaError);
}

// ---- one index per database per process -------------------------------------

TEST_F(SegmentIndexCacheTest, ConnectionsOfOneDatabaseShareOneIndex) {
    const auto loads = segment_index_loads();
    std::vector<std::unique_ptr<Connection>> connections;
    std::vector<std::unique_ptr<SegmentIndexCache>> caches;
    for (int i = 0; i < 4; ++i) {
        connections.push_back(std::make_unique<Connection>(path_));
        caches.push_back(std::make_unique<SegmentIndexCache>(connections.back()->db));
        EXPECT_EQ(segments_seen(*caches.back()), 2u);
        EXPECT_TRUE(caches.back()->shared());
    }
    EXPECT_EQ(segment_index_loads() - loads, 1u);
    EXPECT_EQ(caches[0]->loads() + caches[1]->loads() + caches[2]->loads() + caches[3]->loads(), 1u);
    {
        AcquiredIndex held(*caches[0]);
        for (std::size_t i = 1; i < caches.size(); ++i) {
            AcquiredIndex a(*caches[i]);
            EXPECT_EQ(&caches[i]->index(), &caches[0]->index());
        }
    }

    // The same file by another name is the same database.
    const fs::path link = dir_ / "link.db";
    fs::create_symlink(path_, link);
    Connection by_link(link);
    SegmentIndexCache linked(by_link.db);
    EXPECT_EQ(segments_seen(linked), 2u);
    EXPECT_EQ(segment_index_loads() - loads, 1u);

    // A commit, by one of them or anyone: the next searches load the new
    // state once between them.
    add_segment(connections[1]->db, 1, 9, 2, 0, 3);
    for (auto& cache : caches) EXPECT_EQ(segments_seen(*cache), 3u);
    EXPECT_EQ(segment_index_loads() - loads, 2u);
}

TEST_F(SegmentIndexCacheTest, AnotherProcessesCommitIsSeen) {
    Connection a(path_), b(path_);
    SegmentIndexCache first(a.db), second(b.db);
    EXPECT_EQ(segments_seen(first), 2u);
    EXPECT_EQ(segments_seen(second), 2u);
    // Plain SQL in the stock shell: the schema's triggers move the stamp there too.
    std::string output;
    ASSERT_EQ(testing::run_command("sqlite3 " + testing::shell_quote(path_.string()) +
                                       " \"INSERT INTO segments VALUES (2, 3, 5, 0, 0, x'00000000')\"",
                                   &output),
              0)
        << output;
    const auto loads = segment_index_loads();
    EXPECT_EQ(segments_seen(first), 3u);
    EXPECT_EQ(segments_seen(second), 3u);
    EXPECT_EQ(segment_index_loads() - loads, 1u);
}

TEST_F(SegmentIndexCacheTest, UncommittedWritesAreNeverShared) {
    Connection writer(path_), reader(path_), other(path_);
    SegmentIndexCache writing(writer.db), reading(reader.db), third(other.db);
    EXPECT_EQ(segments_seen(reading), 2u);

    exec_sql(writer.db, "BEGIN");
    add_segment(writer.db, 2, 11, 2, 0, 3);
    EXPECT_EQ(segments_seen(writing), 3u);  // its own rows, in its own copy
    EXPECT_FALSE(writing.shared());
    EXPECT_EQ(segments_seen(reading), 2u);
    EXPECT_EQ(segments_seen(third), 2u);
    exec_sql(writer.db, "ROLLBACK");
    // Back to the committed state: the copy the others hold, not a new load.
    const auto loads = segment_index_loads();
    EXPECT_EQ(segments_seen(writing), 2u);
    EXPECT_TRUE(writing.shared());
    EXPECT_EQ(segment_index_loads(), loads);

    // The rolled-back stamp comes back with other rows: they are what is read.
    add_segment(other.db, 3, 13, 2, 0, 5);
    add_segment(other.db, 3, 13, 2, 6, 9);
    EXPECT_EQ(segments_seen(reading), 4u);
    EXPECT_EQ(segments_seen(writing), 4u);
}

TEST_F(SegmentIndexCacheTest, AnIndexNoConnectionHoldsIsFreed) {
    const auto held = SharedIndexRegistry::process().held_count();
    {
        Connection a(path_), b(path_);
        SegmentIndexCache first(a.db), second(b.db);
        segments_seen(first);
        segments_seen(second);
        EXPECT_EQ(SharedIndexRegistry::process().held_count(), held + 1);
        // A change: each lets the old one go as it takes the new.
        add_segment(a.db, 1, 9, 2, 0, 3);
        segments_seen(first);
        segments_seen(second);
        EXPECT_EQ(SharedIndexRegistry::process().held_count(), held + 1);
    }
    EXPECT_EQ(SharedIndexRegistry::process().held_count(), held);
}

TEST_F(SegmentIndexCacheTest, ADatabaseWithoutTheStampIsReadByEachConnectionItself) {
    {
        Connection c(path_);
        exec_sql(c.db,
                 "DROP TRIGGER posesketch_stamp_segment_insert; DROP TRIGGER posesketch_stamp_segment_delete; "
                 "DROP TRIGGER posesketch_stamp_segment_update; DROP TRIGGER posesketch_stamp_settings_insert; "
                 "DROP TRIGGER posesketch_stamp_settings_update; DELETE FROM posesketch_meta WHERE key = 'index_stamp'");
    }
    Connection a(path_), b(path_);
    SegmentIndexCache first(a.db), second(b.db);
    auto loads = segment_index_loads();
    EXPECT_EQ(segments_seen(first), 2u);
    EXPECT_EQ(segments_seen(second), 2u);
    EXPECT_FALSE(first.shared());
    EXPECT_EQ(segment_index_loads() - loads, 2u);
    add_segment(a.db, 1, 9, 2, 0, 3);  // seen through the data version, as before the stamp
    EXPECT_EQ(segments_seen(second), 3u);

    // A writer adds the stamp; from then on the connections share. Adding
    // it twice (two writers at once) changes nothing.
    ensure_index_stamp(a.db);
    exec_sql(a.db, "DELETE FROM posesketch_meta WHERE key = 'index_stamp'");
    ensure_index_stamp(a.db);
    loads = segment_index_loads();
    EXPECT_EQ(segments_seen(first), 3u);
    EXPECT_EQ(segments_seen(second), 3u);
    EXPECT_TRUE(second.shared());
    EXPECT_EQ(segment_index_loads() - loads, 1u);
    add_segment(b.db, 2, 9, 2, 0, 3);
    EXPECT_EQ(segments_seen(first), 4u);
}

TEST(SegmentIndexCache, AnInMemoryDatabaseIsNotShared) {
    Connection a(":memory:");
    ensure_schema(a.db);
    add_segment(a.db, 0, 5, 1, 0, 9);
    SegmentIndexCache cache(a.db);
    EXPECT_EQ(segments_seen(cache), 1u);
    EXPECT_FALSE(cache.shared());
    const auto loads = cache.loads();
    EXPECT_EQ(segments_seen(cache), 1u);
    EXPECT_EQ(cache.loads(), loads);
    add_segment(a.db, 1, 5, 1, 0, 9);
    EXPECT_EQ(segments_seen(cache), 2u);
}

// Real clips, real searches: threads with a connection each get the answers a
// lone connection gets, from one load.
TEST(SegmentIndexCacheThreads, ThreadsSearchingShareOneIndexAndAnswerAlike) {
    const fs::path dir = testing::fresh_temp_dir("s-shared-index-threads");
    const fs::path db = dir / "clips.db";
    std::vector<std::string> drawings;
    {
        testing::SqlConnection c(db);
        for (int i = 0; i < 6; ++i) {
            testing::ClipSpec spec;
            spec.frames = 40;
            spec.seed = i + 1;
            spec.motion = 25.0;
            const fs::path file = testing::write_clip(dir / ("clip" + std::to_string(i) + ".bvh"), spec);
            ASSERT_EQ(c.value("SELECT bvh_import(?)", {file.string()}), std::to_string(i + 1));
        }
        for (int clip = 1; clip <= 6; ++clip)
            for (int frame : {0, 13, 29})
                drawings.push_back(c.value("SELECT pose_sketch(?, ?)", {std::to_string(clip), std::to_string(frame)}));
    }
    const std::string query =
        "SELECT group_concat(rank || ':' || clip_id || ':' || start_frame || '-' || end_frame || ':' || "
        "matched_parts || ':' || printf('%.4f', score) || ':' || best_frame, ' ') FROM sketch_search(?, ?)";
    const std::vector<std::string> options = {"{}", R"({"rank": "paper"})", R"({"limit": 5, "min_frames": 2})"};
    std::vector<std::string> expected;
    {
        testing::SqlConnection lone(db, true);
        for (const auto& d : drawings)
            for (const auto& o : options) expected.push_back(lone.value(query, {d, o}));
    }
    const auto loads = segment_index_loads();
    constexpr int kThreads = 8;
    std::vector<std::vector<std::string>> answers(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            testing::SqlConnection c(db, true);
            for (int pass = 0; pass < 3; ++pass)
                for (std::size_t i = 0; i < drawings.size(); ++i) {
                    // Each thread in its own order, so that they build the combination indexes at once.
                    const auto& d = drawings[(i + static_cast<std::size_t>(t) * 5) % drawings.size()];
                    for (const auto& o : options)
                        if (pass == 2) answers[t].push_back(c.value(query, {d, o}));
                        else c.value(query, {d, o});
                }
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(segment_index_loads() - loads, 1u);
    for (int t = 0; t < kThreads; ++t) {
        ASSERT_EQ(answers[t].size(), expected.size());
        for (std::size_t i = 0; i < drawings.size(); ++i)
            for (std::size_t o = 0; o < options.size(); ++o)
                EXPECT_EQ(answers[t][i * options.size() + o],
                          expected[((i + static_cast<std::size_t>(t) * 5) % drawings.size()) * options.size() + o])
                    << "thread " << t;
    }
    fs::remove_all(dir);
}

// Rows a hand (or a bug elsewhere) may have written: each is an error naming
// what is wrong, checked before any arithmetic on it (under UBSan an end
// frame near 2^31 overflowed it).
TEST_F(SegmentIndexCacheTest, TamperedRowsAreErrorsNotArithmetic) {
    struct Case {
        const char* values;
        const char* message;
    };
    const Case cases[] = {
        {"(0, 1, 3, 0, 2147483647, x'00000000')",
         "index is inconsistent: a right_arm segment of clip 3 has frames 0..2147483647 (a segment runs from 0 <= start "
         "<= end <= 2147483646); rebuild the index"},
        {"(1, 1, 3, 2147483646, 2147483646, x'00000000')", nullptr},  // the last frame there is: fine
        {"(1, 1, 3, 0, 9223372036854775807, x'')", "has frames 0..9223372036854775807"},
        {"(2, 1, 3, -9223372036854775808, 5, x'')", "has frames -9223372036854775808..5"},
        {"(3, 1, 3, 7, 6, x'')", "has frames 7..6"},
        {"(4, 1, 3, 0, 1, x'0000')", "(frames 0..1) has 2 bytes of directions, not 8"},
        {"(4, 1, 3, 0, 1, 'text')", "(frames 0..1) has 4 bytes of directions, not 8"},
        {"(9, 1, 3, 0, 1, x'')", "has part 9"},
    };
    for (const Case& c : cases) {
        Connection db(path_);
        exec_sql(db.db, "SAVEPOINT tamper");
        exec_sql(db.db, (std::string("INSERT INTO segments VALUES ") + c.values).c_str());
        SegmentIndexCache cache(db.db);
        try {
            AcquiredIndex acquired(cache);
            EXPECT_EQ(c.message, nullptr) << c.values << ": no error";
        } catch (const std::runtime_error& e) {
            ASSERT_NE(c.message, nullptr) << c.values << ": " << e.what();
            EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.values << ": " << e.what();
        }
        exec_sql(db.db, "ROLLBACK TO tamper; RELEASE tamper");
    }
}

}  // namespace
}  // namespace posesketch
