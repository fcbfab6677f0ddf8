#include "database_stamp.h"

namespace posesketch {

std::optional<DatabaseStamp> DatabaseStamp::now(sqlite3* db) {
    DatabaseStamp stamp;
    if (sqlite3_file_control(db, "main", SQLITE_FCNTL_DATA_VERSION, &stamp.data_version) != SQLITE_OK) return std::nullopt;
    if (!sqlite3_get_autocommit(db)) stamp.changes = sqlite3_total_changes64(db);
    return stamp;
}

}  // namespace posesketch
