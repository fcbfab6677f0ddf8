// Ingest SQL functions: placeholder until they land.
#include "sqlite_api.h"

namespace posesketch {
int register_ingest_functions(sqlite3*) { return SQLITE_OK; }
}  // namespace posesketch
