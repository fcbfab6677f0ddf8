// Rebuilds the index (frame_keys and segments) from the stored frame vectors
// with new settings, without the BVH files, in one transaction. The keys and
// segments come from the same code an import runs, so re-indexing gives
// exactly what importing afresh with the new settings would.
#pragma once

#include <string>

#include "features/index_config.h"
#include "sqlite_api.h"

namespace posesketch {

// changes_json: as apply_index_config_json takes it, applied onto the stored
// settings ("{}" rebuilds with them unchanged). Returns the number of frames
// re-indexed. Throws std::invalid_argument for bad settings, SchemaError or
// SqliteError otherwise; on any error the database is left as it was.
long reindex(sqlite3* db, const std::string& changes_json);

}  // namespace posesketch
