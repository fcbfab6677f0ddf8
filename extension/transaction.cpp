#include "transaction.h"

#include "statement.h"

namespace posesketch {

Transaction::Transaction(sqlite3* db, const char* name)
    : db_(db), name_(name), savepoint_(!sqlite3_get_autocommit(db)) {
    exec_sql(db_, savepoint_ ? ("SAVEPOINT " + name_).c_str() : "BEGIN IMMEDIATE");
    open_ = true;
}

Transaction::~Transaction() { rollback(); }

void Transaction::commit() {
    if (!open_) return;
    exec_sql(db_, savepoint_ ? ("RELEASE " + name_).c_str() : "COMMIT");
    open_ = false;
}

void Transaction::rollback() {
    if (!open_) return;
    open_ = false;
    // When SQLite has already rolled the transaction back itself (a full
    // disk, say), there is nothing left to undo and these fail harmlessly.
    if (savepoint_) {
        sqlite3_exec(db_, ("ROLLBACK TO " + name_ + "; RELEASE " + name_).c_str(), nullptr, nullptr, nullptr);
    } else if (!sqlite3_get_autocommit(db_)) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    }
}

}  // namespace posesketch
