// SQL functions that read the stored blobs, used by the views of
// sql/schema.sql and for checking or exporting frames.
#pragma once

#include "sqlite_api.h"

namespace posesketch {

// posesketch_float, posesketch_horizontal_deg, posesketch_vertical_deg,
// posesketch_frame_values.
int register_decode_functions(sqlite3* db);

}  // namespace posesketch
