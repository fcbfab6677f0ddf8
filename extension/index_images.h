// The images of the in-memory index kept in the database (sql/schema.sql,
// "index images"; core/index/segment_index_image.h): written by every import
// and by posesketch_reindex in the transaction of the segments they describe,
// read by a new connection's first search instead of every segment row.
//
// They are current when posesketch_meta 'index_images_stamp' equals the
// index stamp. A writer that finds them current at the start of its unit of
// work writes its clip's image (ClipWriter) and marks them current again at
// its end; one that does not (a database made before them, segments edited
// by hand, an import by an older posesketch) writes them all again from the
// segments. Images are a function of the segments alone, so that the same
// files imported in the same order give the same bytes, whatever --jobs.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "index/segment_index.h"
#include "sqlite_api.h"

namespace posesketch {

// The images describe the segments as the connection reads them now.
bool index_images_current(sqlite3* db);

// Stores the image of every clip of `index` (as built from the segments of
// those clips), replacing any they had.
void write_index_images(sqlite3* db, const SegmentIndex& index);
// Stores one clip's image (encode_clip_image), replacing any it had.
void store_index_image(sqlite3* db, std::int64_t clip_id, const std::string& image);

// Every image written again from the segments, then marked current.
void rewrite_index_images(sqlite3* db);

// Marks the images current at the index stamp as it is now: call only when
// they were current at the start of the unit of work and every clip it
// changed has its image written again.
void mark_index_images_current(sqlite3* db);

// The index from the images; nullptr when they are not current (building
// from the segments is then the answer). A current image that does not
// decode (bytes changed behind SQLite's back, or the stamp set by hand)
// gives nullptr too, and is counted in index_images_rejected().
std::shared_ptr<const SegmentIndex> load_index_from_images(sqlite3* db);

// Loads from images, and images rejected, by any connection of this process.
std::uint64_t index_image_loads();
std::uint64_t index_images_rejected();

}  // namespace posesketch
