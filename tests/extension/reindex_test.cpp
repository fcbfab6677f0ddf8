// Re-indexing from the stored vectors gives exactly the keys and segments of
// an import made with the new settings, and a bad request changes nothing.
#include "reindex.h"

#include <sqlite3.h>

#include <gtest/gtest.h>

#include "database.h"
#include "ingest.h"
#include "statement.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

struct Connection {
    sqlite3* db = nullptr;
    explicit Connection(const fs::path& path) { sqlite3_open(path.string().c_str(), &db); }
    ~Connection() { sqlite3_close(db); }
};

std::string rows(sqlite3* db, const char* sql) {
    Statement query(db, sql);
    std::string out;
    while (query.step()) {
        for (int c = 0; c < sqlite3_column_count(query.get()); ++c) out += query.column_text(c) + "|";
        out += "\n";
    }
    return out;
}

std::string index_rows(sqlite3* db) {
    return rows(db, "SELECT * FROM frame_keys ORDER BY clip_id, frame") + "--\n" +
           rows(db, "SELECT * FROM segments ORDER BY part, key, clip_id, start_frame");
}

class ReindexTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("reindex");
        for (int i = 0; i < 3; ++i) {
            ClipSpec spec;
            spec.frames = 90 + 40 * i;
            spec.seed = i;
            spec.frame_time = i == 1 ? 1.0 / 120 : 1.0 / 30;
            files_.push_back(write_clip(dir_ / ("c" + std::to_string(i) + ".bvh"), spec).string());
        }
        ClipSpec legless;
        legless.legs = false;
        files_.push_back(write_clip(dir_ / "legless.bvh", legless).string());
    }
    void TearDown() override { fs::remove_all(dir_); }

    void import_all(sqlite3* db) {
        Ingester ingester(db);
        for (const auto& f : files_) ingester.ingest_file(f, {});
    }

    fs::path dir_;
    std::vector<std::string> files_;
};

TEST_F(ReindexTest, GivesWhatAFreshImportWithTheSettingsGives) {
    const char* changes =
        R"({"all": {"horizontal_deg": 45, "vertical_deg": 30}, "torso": {"vertical_deg": [20, 60]},)"
        R"( "min_segment_seconds": 0.1, "polar_cap_deg": 10})";
    Connection reindexed(dir_ / "reindexed.db");
    import_all(reindexed.db);
    const std::string before = index_rows(reindexed.db);
    // Indexed clips only: the legless one has no vectors.
    EXPECT_EQ(reindex(reindexed.db, changes), 90 + 130 + 170);
    const std::string after = index_rows(reindexed.db);
    EXPECT_NE(after, before);

    Connection fresh(dir_ / "fresh.db");
    ensure_schema(fresh.db);
    write_index_config(fresh.db, apply_index_config_json(IndexConfig{}, changes));
    import_all(fresh.db);
    EXPECT_EQ(index_rows(fresh.db), after);
    EXPECT_EQ(read_index_config_json(fresh.db), read_index_config_json(reindexed.db));

    // And back: the defaults give the first import's index again.
    const std::string defaults = IndexConfig{}.to_json();
    reindex(reindexed.db, defaults);
    EXPECT_EQ(index_rows(reindexed.db), before);
}

TEST_F(ReindexTest, BadSettingsChangeNothing) {
    Connection db(dir_ / "db.db");
    import_all(db.db);
    const std::string before = index_rows(db.db);
    const std::string config = read_index_config_json(db.db);
    for (const char* bad : {"not json", R"({"torso": {"vertical_deg": 0}})", R"({"elbow": {}})",
                            R"({"min_segment_seconds": -1})"}) {
        EXPECT_THROW(reindex(db.db, bad), std::invalid_argument) << bad;
    }
    EXPECT_EQ(index_rows(db.db), before);
    EXPECT_EQ(read_index_config_json(db.db), config);
    EXPECT_TRUE(sqlite3_get_autocommit(db.db));
}

TEST_F(ReindexTest, DatabaseWithoutTheSchemaIsRefused) {
    Connection db(dir_ / "empty.db");
    EXPECT_THROW(reindex(db.db, "{}"), SchemaError);
}

TEST_F(ReindexTest, GapInTheVectorsIsReportedAndRolledBack) {
    Connection db(dir_ / "db.db");
    import_all(db.db);
    const std::string before = index_rows(db.db);
    exec_sql(db.db, "DELETE FROM frame_vectors WHERE clip_id = 2 AND frame = 50");
    try {
        reindex(db.db, R"({"all": {"vertical_deg": 45}})");
        FAIL() << "no error";
    } catch (const SchemaError& e) {
        EXPECT_NE(std::string(e.what()).find("clip 2 lack frame 50"), std::string::npos) << e.what();
    }
    EXPECT_EQ(index_rows(db.db), before);
}

// Stored values are checked before they are used: a tampered row is an
// error naming it, and the index is left as it was.
TEST_F(ReindexTest, TamperedRowsAreErrorsAndChangeNothing) {
    Connection db(dir_ / "db.db");
    import_all(db.db);
    const std::string before = index_rows(db.db);
    const std::pair<const char*, const char*> cases[] = {
        {"UPDATE clips SET frame_count = 1099511627776 WHERE clip_id = 2", "clip 2 has frame_count 1099511627776"},
        {"UPDATE clips SET frame_count = -5 WHERE clip_id = 2", "clip 2 has frame_count -5"},
        {"UPDATE clips SET frame_count = 7 WHERE clip_id = 2", "clip 2 has 7 frames but 130 frame_vectors"},
        {"UPDATE clips SET frame_time = 0 WHERE clip_id = 1", "clip 1 has frame_time 0.0 (a positive number of seconds)"},
        {"UPDATE clips SET frame_time = 'soon' WHERE clip_id = 1", "clip 1 has frame_time soon"},
        {"UPDATE frame_vectors SET vectors = x'0000c07f' || substr(vectors, 5) WHERE clip_id = 3 AND frame = 4",
         "vector blob: float 0 is not finite"},
        {"UPDATE frame_vectors SET vectors = x'00' WHERE clip_id = 3 AND frame = 4", "vector blob: 1 bytes, expected 132"},
        {"UPDATE skeletons SET up_axis = 'x' WHERE skeleton_id = 1", nullptr},  // refused by the schema's CHECK
    };
    for (const auto& [tamper, message] : cases) {
        exec_sql(db.db, "SAVEPOINT tamper");
        try {
            exec_sql(db.db, tamper);
        } catch (const SqliteError& e) {
            EXPECT_EQ(message, nullptr) << tamper << ": " << e.what();
            exec_sql(db.db, "ROLLBACK TO tamper; RELEASE tamper");
            continue;
        }
        try {
            reindex(db.db, R"({"all": {"vertical_deg": 45}, "min_segment_seconds": 0.1})");
            ADD_FAILURE() << tamper << ": no error";
        } catch (const std::exception& e) {
            ASSERT_NE(message, nullptr) << tamper << ": " << e.what();
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << tamper << ": " << e.what();
        }
        exec_sql(db.db, "ROLLBACK TO tamper; RELEASE tamper");
        EXPECT_EQ(index_rows(db.db), before) << tamper;
    }
}

}  // namespace
}  // namespace posesketch
