// Entry point of posesketch.so: `.load ./build/posesketch` in the sqlite3
// shell, or sqlite3_load_extension(db, "posesketch", ...). The loader, built
// with SQLITE_CORE, calls sqlite3_posesketch_init directly on its connection.
#include "sqlite_api.h"

#include <sqlite3ext.h>
SQLITE_EXTENSION_INIT1

namespace {
// The oldest SQLite whose API table holds every routine the extension calls:
// sqlite3_vtab_in and sqlite3_vtab_in_first/next (sketch_search's clip_id IN
// lists) came in 3.38.0. Through an older library's shorter table those calls
// would jump past its end, so such a library is refused.
constexpr int kOldestSqlite = 3038000;
constexpr const char* kOldestSqliteText = "3.38.0";
}  // namespace

extern "C" __attribute__((visibility("default"))) int sqlite3_posesketch_init(
    sqlite3* db, char** error_message, const sqlite3_api_routines* api) {
    SQLITE_EXTENSION_INIT2(api);
    if (sqlite3_libversion_number() < kOldestSqlite) {
        if (error_message)
            *error_message = sqlite3_mprintf("posesketch needs SQLite %s or later; this program runs SQLite %s",
                                             kOldestSqliteText, sqlite3_libversion());
        return SQLITE_ERROR;
    }
    int rc = posesketch::register_ingest_functions(db);
    if (rc == SQLITE_OK) rc = posesketch::register_sketch_search(db);
    if (rc == SQLITE_OK) rc = posesketch::register_sketch_sequence(db);
    if (rc == SQLITE_OK) rc = posesketch::register_export_functions(db);
    if (rc == SQLITE_OK) rc = posesketch::register_picture_functions(db);
    return rc;
}
