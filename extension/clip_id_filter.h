// A `clip_id = ?` or `clip_id IN (...)` constraint on a table-valued
// function's clip_id column, taken by the function rather than checked by
// SQLite after it: sketch_search (and anything else that searches) applies it
// while it selects, so that its limit counts only those clips. The planner
// side (xBestIndex) finds the constraint and asks for an IN list whole
// (sqlite3_vtab_in, SQLite 3.38.0 or later); the cursor side (xFilter) reads
// the value or the list into an AllowedClips.
#pragma once

#include "query/allowed_clips.h"
#include "sqlite_api.h"

namespace posesketch {

// How the constraint reaches xFilter, as bits of idxNum.
constexpr int kClipIdEquals = 1 << 8;  // one value
constexpr int kClipIdIn = 1 << 9;      // an IN list, all values at once

// The first usable clip_id = (or IN) constraint of info on column
// `clip_id_column`, or -1 when there is none.
int clip_id_constraint(const sqlite3_index_info* info, int clip_id_column);

// For that constraint: kClipIdIn when SQLite will hand its IN list whole to
// xFilter, kClipIdEquals otherwise (one value a call).
int clip_id_filter_kind(sqlite3_index_info* info, int constraint);

// The clips the constraint's argument allows. What compares equal to an
// INTEGER clip_id: whole numbers (3, 3.0, '3'); NULL and anything else match
// no clip. Returns an SQLite error code from walking an IN list, else SQLITE_OK.
int read_allowed_clips(sqlite3_value* argument, int kind, AllowedClips& out);

}  // namespace posesketch
