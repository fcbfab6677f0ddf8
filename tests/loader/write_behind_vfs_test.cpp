// The loader's write-behind VFS on real files: a database written through it
// holds what one written through SQLite's own VFS holds, byte for byte, and
// it asks for the write-back of the WAL as it grows and of the database as a
// checkpoint fills it.
#include "write_behind_vfs.h"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

void exec(sqlite3* db, const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
        const std::string message = error ? error : "?";
        sqlite3_free(error);
        throw std::runtime_error(sql + ": " + message);
    }
}

std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

// Writes 8 MB of rows in one transaction into a new WAL database, then
// checkpoints it whole; returns the write-backs asked for meanwhile.
std::uint64_t write_database(const fs::path& path, const char* vfs) {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(path.string().c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, vfs) != SQLITE_OK)
        throw std::runtime_error("cannot open " + path.string());
    const std::uint64_t before = write_behind_requests();
    exec(db, "PRAGMA page_size = 16384; PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL");
    exec(db, "CREATE TABLE t(k INTEGER PRIMARY KEY, v BLOB)");
    exec(db, "BEGIN; WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 8000) "
             "INSERT INTO t SELECT i, printf('%01000d', i) FROM n; COMMIT");
    exec(db, "PRAGMA wal_checkpoint(TRUNCATE)");
    const std::uint64_t asked = write_behind_requests() - before;
    sqlite3_close(db);
    return asked;
}

TEST(WriteBehindVfs, WritesTheSameDatabaseAndAsksForWriteBack) {
    const fs::path dir = testing::fresh_temp_dir("write-behind");
    ASSERT_NE(write_behind_vfs(), nullptr);
    EXPECT_STREQ(write_behind_vfs(), "posesketch-write-behind");  // registered once
    EXPECT_NE(sqlite3_vfs_find(nullptr), sqlite3_vfs_find(write_behind_vfs())) << "not made the default";

    const std::uint64_t asked = write_database(dir / "behind.db", write_behind_vfs());
    EXPECT_EQ(write_database(dir / "plain.db", nullptr), 0u);
    // 8 MB into the WAL, then into the database: a request each 256 KiB.
    EXPECT_GE(asked, 2u * 8 * 4 - 4) << "write-back requests";
    EXPECT_TRUE(file_bytes(dir / "behind.db") == file_bytes(dir / "plain.db"));
    EXPECT_GT(fs::file_size(dir / "behind.db"), 8000000u);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
