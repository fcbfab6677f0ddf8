// Everything the database stores of one clip, row by row as text, so that
// a clip can be compared with the same clip imported into another database
// (a round trip through bvh_export) whatever its clip_id there.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sql_connection.h"

namespace posesketch::testing {

struct ClipTables {
    std::string clip;      // frame_count, frame_time (17 digits)
    std::string skeleton;  // signature, up axis, overrides, counts, indexed, missing roles
    std::vector<std::string> joints, frames, vectors, keys, segments;
};

// frames [first, last] only, when last >= first (segments are then left out:
// a range makes segments of its own).
ClipTables clip_tables(const SqlConnection& db, std::int64_t clip_id, long first = 0, long last = -1);

}  // namespace posesketch::testing
