// Whether a connection's main database may have changed since a moment: the
// pager's data version (SQLITE_FCNTL_DATA_VERSION), which moves on every
// commit to the main database, by this connection or any other, in this
// process or another; and inside an open transaction this connection's
// change count as well, since its uncommitted writes do not move the data
// version. Read it while a statement holds the read transaction that the
// cached data then serves, so that both belong to one snapshot.
#pragma once

#include <cstdint>
#include <optional>

#include "sqlite_api.h"

namespace posesketch {

struct DatabaseStamp {
    unsigned data_version = 0;
    std::int64_t changes = -1;  // own change count, inside a transaction only

    // nullopt when the database cannot tell its data version: then nothing
    // derived from it may be kept.
    static std::optional<DatabaseStamp> now(sqlite3* db);
    bool operator==(const DatabaseStamp& o) const { return data_version == o.data_version && changes == o.changes; }
};

}  // namespace posesketch
