// sketch_search: placeholder until the table-valued function lands.
#include "sqlite_api.h"

namespace posesketch {
int register_sketch_search(sqlite3*) { return SQLITE_OK; }
}  // namespace posesketch
