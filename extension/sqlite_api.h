// The one place the SQLite headers come in. Built into posesketch.so, calls go
// through the loadable-extension API table (never linked to libsqlite3); built
// into the loader (SQLITE_CORE), the same sources call libsqlite3 directly.
#pragma once

#include <sqlite3ext.h>
SQLITE_EXTENSION_INIT3

namespace posesketch {
// Registered by entry_point.cpp, defined by the files that own each feature.
int register_ingest_functions(sqlite3* db);   // bvh_import, posesketch_reindex, decoders
int register_sketch_search(sqlite3* db);      // the sketch_search table-valued function
int register_sketch_sequence(sqlite3* db);    // the sketch_sequence table-valued function
int register_export_functions(sqlite3* db);   // bvh_export
int register_picture_functions(sqlite3* db);  // pose_svg, sketch_svg, motion_svg, pose_sketch
}  // namespace posesketch
