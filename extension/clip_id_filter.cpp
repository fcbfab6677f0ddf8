// A clip_id constraint taken by a table-valued function (clip_id_filter.h).
#include "clip_id_filter.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace posesketch {

int clip_id_constraint(const sqlite3_index_info* info, int clip_id_column) {
    for (int i = 0; i < info->nConstraint; ++i) {
        const auto& c = info->aConstraint[i];
        if (c.iColumn == clip_id_column && c.usable && c.op == SQLITE_INDEX_CONSTRAINT_EQ) return i;
    }
    return -1;
}

int clip_id_filter_kind(sqlite3_index_info* info, int constraint) {
    return sqlite3_vtab_in(info, constraint, 1) ? kClipIdIn : kClipIdEquals;
}

int read_allowed_clips(sqlite3_value* argument, int kind, AllowedClips& out) {
    std::vector<std::int64_t> ids;
    const auto add = [&](sqlite3_value* v) {
        const int type = sqlite3_value_numeric_type(v);
        if (type == SQLITE_INTEGER) {
            ids.push_back(sqlite3_value_int64(v));
        } else if (type == SQLITE_FLOAT) {
            const double d = sqlite3_value_double(v);
            if (d == std::floor(d) && std::fabs(d) < 9.2e18) ids.push_back(static_cast<std::int64_t>(d));
        }
    };
    if (kind == kClipIdIn) {
        sqlite3_value* v = nullptr;
        int rc = sqlite3_vtab_in_first(argument, &v);
        for (; rc == SQLITE_OK && v; rc = sqlite3_vtab_in_next(argument, &v)) add(v);
        if (rc != SQLITE_OK && rc != SQLITE_DONE) return rc;
    } else {
        add(argument);
    }
    out = AllowedClips::only(std::move(ids));
    return SQLITE_OK;
}

}  // namespace posesketch
