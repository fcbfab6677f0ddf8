#include "statement.h"

#include <utility>

namespace posesketch {

void throw_sqlite_error(sqlite3* db, int code, const std::string& context) {
    std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(code);
    throw SqliteError(code, context.empty() ? message : context + ": " + message);
}

void exec_sql(sqlite3* db, const char* sql) {
    char* error = nullptr;
    const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &error);
    if (rc != SQLITE_OK) {
        std::string message = error ? error : sqlite3_errstr(rc);
        sqlite3_free(error);
        throw SqliteError(rc, message);
    }
}

Statement::Statement(sqlite3* db, const char* sql, bool persistent) : db_(db) {
    const int rc = sqlite3_prepare_v3(db, sql, -1, persistent ? SQLITE_PREPARE_PERSISTENT : 0, &stmt_, nullptr);
    if (rc != SQLITE_OK) {
        sqlite3_finalize(stmt_);
        stmt_ = nullptr;
        throw_sqlite_error(db, rc, std::string("cannot prepare \"") + sql + "\"");
    }
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), stmt_(std::exchange(other.stmt_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
    if (this != &other) {
        sqlite3_finalize(stmt_);
        db_ = std::exchange(other.db_, nullptr);
        stmt_ = std::exchange(other.stmt_, nullptr);
    }
    return *this;
}

namespace {
void check_bind(sqlite3* db, int rc) {
    if (rc != SQLITE_OK) throw_sqlite_error(db, rc, "cannot bind a parameter");
}
}  // namespace

Statement& Statement::bind(int i, std::int64_t value) {
    check_bind(db_, sqlite3_bind_int64(stmt_, i, value));
    return *this;
}

Statement& Statement::bind(int i, double value) {
    check_bind(db_, sqlite3_bind_double(stmt_, i, value));
    return *this;
}

Statement& Statement::bind_null(int i) {
    check_bind(db_, sqlite3_bind_null(stmt_, i));
    return *this;
}

Statement& Statement::bind_text(int i, std::string_view text) {
    check_bind(db_, sqlite3_bind_text64(stmt_, i, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
    return *this;
}

Statement& Statement::bind_static_blob(int i, const void* data, std::size_t size) {
    // A zero-length blob with a null pointer would bind NULL; "" keeps it a blob.
    check_bind(db_, sqlite3_bind_blob64(stmt_, i, size ? data : "", size, SQLITE_STATIC));
    return *this;
}

bool Statement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) {
        sqlite3_reset(stmt_);
        return false;
    }
    std::string message = sqlite3_errmsg(db_);
    sqlite3_reset(stmt_);
    throw SqliteError(rc, message);
}

void Statement::run() {
    while (step()) {
    }
}

void Statement::reset() { sqlite3_reset(stmt_); }

std::int64_t Statement::column_int64(int i) const { return sqlite3_column_int64(stmt_, i); }
double Statement::column_double(int i) const { return sqlite3_column_double(stmt_, i); }
std::string Statement::column_text(int i) const {
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
    return text ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))) : std::string();
}
bool Statement::column_is_null(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
const void* Statement::column_blob(int i) const { return sqlite3_column_blob(stmt_, i); }
std::size_t Statement::column_bytes(int i) const {
    return static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i));
}

}  // namespace posesketch
