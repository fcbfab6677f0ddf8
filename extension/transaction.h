// A unit of work that either lands whole or leaves nothing: its own
// transaction when the connection has none open (BEGIN IMMEDIATE ... COMMIT),
// else a SAVEPOINT inside the caller's. Outside a transaction a SAVEPOINT
// would do the same but also keep a sub-journal copy of every page the work
// changes, which BEGIN does not need.
//
// IMMEDIATE because every unit of work here writes: it takes the write lock
// at its start, waiting in the connection's busy handler while another
// writer (another loader, say) holds it. A deferred BEGIN would read first
// and then upgrade, and in WAL mode an upgrade after another connection's
// commit fails at once with SQLITE_BUSY_SNAPSHOT, without calling the busy
// handler: hundreds of files of concurrent loaders failed that way. What the
// work reads (is this content imported? the next clip id) is then also read
// under the lock, so two writers cannot both decide to write the same clip.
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
