// Creating the schema, refusing other versions, and the stored settings.
#include "database.h"

#include <sqlite3.h>

#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "base/version.h"
#include "schema_sql.h"
#include "statement.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

class DatabaseTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = testing::fresh_temp_dir("database");
        sqlite3_open((dir_ / "db.db").string().c_str(), &db_);
    }
    void TearDown() override {
        sqlite3_close(db_);
        fs::remove_all(dir_);
    }
    std::string text(const char* sql) {
        Statement query(db_, sql);
        return query.step() ? query.column_text(0) : std::string("(no row)");
    }
    sqlite3* db_ = nullptr;
    fs::path dir_;
};

TEST_F(DatabaseTest, EmptyDatabaseGetsTheSchemaInWalMode) {
    EXPECT_FALSE(has_schema(db_));
    ensure_schema(db_);
    EXPECT_TRUE(has_schema(db_));
    EXPECT_EQ(text("SELECT value FROM posesketch_meta WHERE key = 'schema_version'"), std::to_string(kSchemaVersion));
    EXPECT_EQ(text("SELECT value FROM posesketch_meta WHERE key = 'index_config'"), IndexConfig{}.to_json());
    EXPECT_EQ(text("PRAGMA journal_mode"), "wal");
    EXPECT_EQ(text("PRAGMA page_size"), "16384");
    EXPECT_EQ(text("SELECT group_concat(name, ',') FROM parts"), "right_arm,left_arm,right_leg,left_leg,torso");
    for (const char* table :
         {"skeletons", "joints", "clips", "clip_warnings", "frames", "frame_vectors", "frame_keys", "segments"})
        EXPECT_EQ(text((std::string("SELECT count(*) FROM sqlite_schema WHERE name = '") + table + "'").c_str()), "1")
            << table;
    // A second call finds it and leaves it alone.
    ensure_schema(db_);
    EXPECT_EQ(text("SELECT count(*) FROM parts"), "5");
}

// A connection that chose a journal mode of its own keeps it (the loader
// builds a new database with the journal in memory, then switches it to WAL).
TEST_F(DatabaseTest, AJournalModeTheConnectionChoseIsKept) {
    for (const char* mode : {"memory", "truncate"}) {
        sqlite3* db = nullptr;
        const fs::path path = dir_ / (std::string(mode) + ".db");
        ASSERT_EQ(sqlite3_open(path.string().c_str(), &db), SQLITE_OK);
        exec_sql(db, (std::string("PRAGMA journal_mode = ") + mode).c_str());
        ensure_schema(db);
        {
            // Finalized before the close, which fails while a statement lives.
            Statement query(db, "PRAGMA journal_mode");
            EXPECT_TRUE(query.step());
            EXPECT_EQ(query.column_text(0), mode);
            query.reset();
            Statement page(db, "PRAGMA page_size");
            EXPECT_TRUE(page.step());
            EXPECT_EQ(page.column_text(0), "16384") << mode;
            page.reset();
        }
        EXPECT_TRUE(has_schema(db));
        EXPECT_EQ(sqlite3_close(db), SQLITE_OK);
    }
}

TEST_F(DatabaseTest, DatabaseWithTablesOfItsOwnKeepsItsPageSize) {
    exec_sql(db_, "CREATE TABLE notes(x); INSERT INTO notes VALUES (1)");
    const std::string page_size = text("PRAGMA page_size");
    ensure_schema(db_);
    EXPECT_TRUE(has_schema(db_));
    EXPECT_EQ(text("PRAGMA page_size"), page_size);
    EXPECT_EQ(text("SELECT x FROM notes"), "1");
}

TEST_F(DatabaseTest, OtherSchemaVersionIsRefusedWithTheVersions) {
    ensure_schema(db_);
    exec_sql(db_, "UPDATE posesketch_meta SET value = 7 WHERE key = 'schema_version'");
    try {
        ensure_schema(db_);
        FAIL() << "no error";
    } catch (const SchemaError& e) {
        EXPECT_STREQ(e.what(), "database schema version 7, this posesketch reads version 4");
    }
    EXPECT_THROW(check_schema(db_), SchemaError);
}

// Version 1 had no direction cells; version 2's cell 0 did not tell a bone
// without a direction from one pointing just above the left.
TEST_F(DatabaseTest, OlderSchemaVersionSaysHowToMoveOn) {
    ensure_schema(db_);
    for (int version : {1, 2}) {
        exec_sql(db_, ("UPDATE posesketch_meta SET value = " + std::to_string(version) + " WHERE key = 'schema_version'").c_str());
        try {
            check_schema(db_);
            ADD_FAILURE() << "no error for version " << version;
        } catch (const SchemaError& e) {
            EXPECT_EQ(std::string(e.what()), "database schema version " + std::to_string(version) +
                                                 ", this posesketch reads version 4 "
                                                 "(import the clips again into a new database)");
        }
    }
}

// Version 3 had everything but clip_warnings: it is read as it is, and the
// first writer adds the table, the very statement a new database runs.
TEST_F(DatabaseTest, VersionThreeIsReadAsItIsAndUpgradedInPlace) {
    ensure_schema(db_);
    const std::string fresh = text("SELECT sql FROM sqlite_schema WHERE name = 'clip_warnings'");
    EXPECT_EQ(fresh.rfind("CREATE TABLE clip_warnings(", 0), 0u) << fresh;
    exec_sql(db_, "DROP TABLE clip_warnings; UPDATE posesketch_meta SET value = 3 WHERE key = 'schema_version'; "
                  "CREATE TABLE mine(x); INSERT INTO mine VALUES (42)");
    EXPECT_NO_THROW(check_schema(db_));
    EXPECT_EQ(text("SELECT value FROM posesketch_meta WHERE key = 'schema_version'"), "3");
    ensure_schema(db_);
    EXPECT_EQ(text("SELECT value FROM posesketch_meta WHERE key = 'schema_version'"), "4");
    EXPECT_EQ(text("SELECT sql FROM sqlite_schema WHERE name = 'clip_warnings'"), fresh);
    EXPECT_EQ(text("SELECT x FROM mine"), "42");
    EXPECT_TRUE(sqlite3_get_autocommit(db_));
    // A database that cannot be upgraded says why and stays version 3.
    exec_sql(db_, "DROP TABLE clip_warnings; UPDATE posesketch_meta SET value = 3 WHERE key = 'schema_version'; "
                  "CREATE VIEW clip_warnings AS SELECT 1");
    try {
        ensure_schema(db_);
        FAIL() << "no error";
    } catch (const SchemaError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot upgrade the posesketch schema from version 3: "), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(text("SELECT value FROM posesketch_meta WHERE key = 'schema_version'"), "3");
    EXPECT_TRUE(sqlite3_get_autocommit(db_));
}

TEST_F(DatabaseTest, NoSchemaIsSaidSo) {
    try {
        check_schema(db_);
        FAIL() << "no error";
    } catch (const SchemaError& e) {
        EXPECT_NE(std::string(e.what()).find("no posesketch schema"), std::string::npos) << e.what();
    }
}

TEST_F(DatabaseTest, ClashingTableLeavesTheDatabaseAsItWas) {
    exec_sql(db_, "CREATE TABLE clips(x)");
    try {
        ensure_schema(db_);
        FAIL() << "no error";
    } catch (const SchemaError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot create the posesketch schema: table clips already exists"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(has_schema(db_));
    EXPECT_EQ(text("SELECT count(*) FROM sqlite_schema"), "1");
    EXPECT_TRUE(sqlite3_get_autocommit(db_));
}

TEST_F(DatabaseTest, IndexConfigRoundTrips) {
    ensure_schema(db_);
    IndexConfig config;
    config.cells[4][0].vertical_deg = 30;
    config.min_segment_seconds = 0.25;
    write_index_config(db_, config);
    EXPECT_EQ(read_index_config(db_).to_json(), config.to_json());
    EXPECT_EQ(read_index_config_json(db_), config.to_json());
    exec_sql(db_, "UPDATE posesketch_meta SET value = '{\"bogus\": 1}' WHERE key = 'index_config'");
    EXPECT_THROW(read_index_config(db_), SchemaError);
}

TEST(SchemaSql, IsTheFileInTheSourceTree) {
    std::ifstream in(testing::source_dir() / "sql" / "schema.sql", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, kSchemaSql);
}

}  // namespace
}  // namespace posesketch
