// SegmentIndexCache on real database files: read once, read again exactly
// when the main database changed (another connection's commit, this
// connection's writes inside a transaction and their rollback), not for
// writes elsewhere; errors for a missing schema and a broken row.
#include <sqlite3.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "database.h"
#include "segment_index_cache.h"
#include "statement.h"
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
