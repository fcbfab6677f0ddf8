// Prepared statements that finalize themselves, and SQLite errors as
// exceptions, so that the ingest code reads as a sequence of steps and any
// failure unwinds to the one place that rolls the clip back.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sqlite_api.h"

namespace posesketch {

class SqliteError : public std::runtime_error {
public:
    SqliteError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
    int code() const { return code_; }

private:
    int code_;
};

// Throws SqliteError with the connection's message, prefixed by context.
[[noreturn]] void throw_sqlite_error(sqlite3* db, int code, const std::string& context);

// Runs SQL that returns no rows (several statements allowed).
void exec_sql(sqlite3* db, const char* sql);

class Statement {
public:
    Statement() = default;
    // persistent: the statement is reused many times (SQLITE_PREPARE_PERSISTENT).
    Statement(sqlite3* db, const char* sql, bool persistent = false);
    ~Statement();
    Statement(Statement&& other) noexcept;
    Statement& operator=(Statement&& other) noexcept;
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    // Parameters are 1-based, as in SQLite.
    Statement& bind(int i, std::int64_t value);
    Statement& bind(int i, double value);
    Statement& bind_null(int i);
    // The text is copied.
    Statement& bind_text(int i, std::string_view text);
    // The bytes must stay valid until the next step() or reset().
    Statement& bind_static_blob(int i, const void* data, std::size_t size);

    // true: a row is ready. false: done, and the statement has been reset.
    // Throws SqliteError (after resetting) on failure.
    bool step();
    // Runs a statement that returns no rows, then resets it.
    void run();
    void reset();

    std::int64_t column_int64(int i) const;
    double column_double(int i) const;
    std::string column_text(int i) const;
    bool column_is_null(int i) const;
    const void* column_blob(int i) const;
    std::size_t column_bytes(int i) const;

    sqlite3_stmt* get() const { return stmt_; }

private:
    sqlite3* db_ = nullptr;
    sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace posesketch
