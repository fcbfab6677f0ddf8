// Entry point of posesketch.so: `.load ./build/posesketch` in the sqlite3
// shell, or sqlite3_load_extension(db, "posesketch", ...). The loader, built
// with SQLITE_CORE, calls sqlite3_posesketch_init directly on its connection.
#include "sqlite_api.h"

#include <sqlite3ext.h>
SQLITE_EXTENSION_INIT1

extern "C" __attribute__((visibility("default"))) int sqlite3_posesketch_init(
    sqlite3* db, char** error_message, const sqlite3_api_routines* api) {
    SQLITE_EXTENSION_INIT2(api);
    (void)error_message;
    int rc = posesketch::register_ingest_functions(db);
    if (rc == SQLITE_OK) rc = posesketch::register_sketch_search(db);
    if (rc == SQLITE_OK) rc = posesketch::register_export_functions(db);
    if (rc == SQLITE_OK) rc = posesketch::register_picture_functions(db);
    return rc;
}
