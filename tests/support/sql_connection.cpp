#include "sql_connection.h"

#include <charconv>

#include <gtest/gtest.h>

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error, const struct sqlite3_api_routines* api);

namespace posesketch::testing {

SqlConnection::SqlConnection(const std::filesystem::path& path, bool readonly) {
    const int flags = readonly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db_, flags, nullptr), SQLITE_OK) << path;
    char* message = nullptr;
    EXPECT_EQ(sqlite3_posesketch_init(db_, &message, nullptr), SQLITE_OK) << (message ? message : "");
    sqlite3_free(message);
}

SqlConnection::~SqlConnection() { EXPECT_EQ(sqlite3_close(db_), SQLITE_OK) << sqlite3_errmsg(db_); }

SqlRows SqlConnection::rows(const std::string& sql, const std::vector<SqlValue>& params, std::string* error) const {
    SqlRows out;
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr);
    for (std::size_t i = 0; rc == SQLITE_OK && i < params.size(); ++i) {
        const int at = static_cast<int>(i) + 1;
        long long n = 0;
        if (!params[i]) {
            rc = sqlite3_bind_null(stmt, at);
        } else if (const auto r = std::from_chars(params[i]->data(), params[i]->data() + params[i]->size(), n);
                   r.ec == std::errc() && std::to_string(n) == *params[i]) {  // "0001" stays text
            rc = sqlite3_bind_int64(stmt, at, n);
        } else {
            rc = sqlite3_bind_text(stmt, at, params[i]->c_str(), -1, SQLITE_TRANSIENT);
        }
    }
    while (rc == SQLITE_OK && (rc = sqlite3_step(stmt)) == SQLITE_ROW) {
        rc = SQLITE_OK;
        std::vector<SqlValue> row;
        for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
            if (sqlite3_column_type(stmt, c) == SQLITE_NULL) {
                row.push_back(std::nullopt);
                continue;
            }
            const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt, c));
            row.push_back(std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt, c))));
        }
        out.push_back(std::move(row));
    }
    if (rc == SQLITE_DONE) rc = SQLITE_OK;
    if (rc != SQLITE_OK) {
        if (error) *error = sqlite3_errmsg(db_);
        else ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
        out.clear();
    }
    sqlite3_finalize(stmt);
    return out;
}

std::string SqlConnection::value(const std::string& sql, const std::vector<SqlValue>& params) const {
    const SqlRows r = rows(sql, params);
    return r.empty() || r[0].empty() || !r[0][0] ? std::string() : *r[0][0];
}

std::string SqlConnection::error(const std::string& sql, const std::vector<SqlValue>& params) const {
    std::string message = "(no error)";
    rows(sql, params, &message);
    return message;
}

}  // namespace posesketch::testing
