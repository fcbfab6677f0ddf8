// A real SQLite connection with the posesketch functions registered in the
// process (the library the loader links), and queries whose answers come
// back as text, as a client would print them.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sqlite3.h>

namespace posesketch::testing {

using SqlValue = std::optional<std::string>;  // NULL, or the text SQLite gives
using SqlRows = std::vector<std::vector<SqlValue>>;

class SqlConnection {
public:
    // Opens (creating) the database file. readonly: opens it read-only.
    explicit SqlConnection(const std::filesystem::path& path, bool readonly = false);
    ~SqlConnection();
    SqlConnection(const SqlConnection&) = delete;
    SqlConnection& operator=(const SqlConnection&) = delete;
    sqlite3* get() const { return db_; }

    // Parameters bind as integers when they are one written plainly ("12",
    // not "012"), else as text
    // (nullopt binds NULL). On error: no rows, and the message in *error,
    // or a test failure when error is null.
    SqlRows rows(const std::string& sql, const std::vector<SqlValue>& params = {}, std::string* error = nullptr) const;
    // The first column of the first row ("" when there is none).
    std::string value(const std::string& sql, const std::vector<SqlValue>& params = {}) const;
    // The error message of a statement that must fail ("(no error)" if it does not).
    std::string error(const std::string& sql, const std::vector<SqlValue>& params = {}) const;

private:
    sqlite3* db_ = nullptr;
};

}  // namespace posesketch::testing
