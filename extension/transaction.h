// A unit of work that either lands whole or leaves nothing: its own
// transaction when the connection has none open (BEGIN ... COMMIT), else a
// SAVEPOINT inside the caller's. Outside a transaction a SAVEPOINT would do
// the same but also keep a sub-journal copy of every page the work changes,
// which BEGIN does not need.
#pragma once

#include <string>

#include "sqlite_api.h"

namespace posesketch {

class Transaction {
public:
    // name: the savepoint's, when one is used. Throws SqliteError.
    Transaction(sqlite3* db, const char* name);
    // Rolls back unless committed; never throws.
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;

    // Throws SqliteError; the work is then still open and rolled back by the destructor.
    void commit();
    void rollback();

private:
    sqlite3* db_;
    std::string name_;
    bool savepoint_;
    bool open_ = false;
};

}  // namespace posesketch
