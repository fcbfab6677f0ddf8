// A stored clip, or a range of its frames, written back out as BVH: the
// hierarchy as imported and the stored channel values, every number in its
// shortest round-trip form, so that importing the text again stores the very
// same values (frame_encoding.h). The SQL function bvh_export() and
// `posesketch-load --export` both write through write_clip_bvh.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>

#include "sqlite_api.h"

namespace posesketch {

struct FrameRange {
    long first;
    long last;  // inclusive
};

// The whole clip, or frames [range.first, range.last] (0-based). Returns the
// number of frames written. Throws ClipRequestError (stored_clip.h) for an
// unknown clip or a range outside it, std::runtime_error for stored rows
// that are missing or damaged; out then holds a partial text.
long write_clip_bvh(sqlite3* db, std::int64_t clip_id, const std::optional<FrameRange>& range, std::ostream& out);
// The same for a clip already read.
struct StoredClip;
long write_clip_bvh(sqlite3* db, const StoredClip& clip, const std::optional<FrameRange>& range, std::ostream& out);

// bvh_export(clip_id [, first_frame, last_frame]).
int register_export_functions(sqlite3* db);

}  // namespace posesketch
