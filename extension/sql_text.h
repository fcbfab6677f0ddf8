// Every SQL statement the extension runs against the posesketch tables, in
// one place (as FTS5 keeps its statements in fts5_storage.c), grouped by the
// file that runs it: a change of the schema (sql/schema.sql) is checked
// against this file alone. Not here: the schema itself (sql/schema.sql,
// embedded as schema_sql.h), the sketch_search table's declaration (beside
// its column numbers in sketch_search.cpp) and the transaction statements
// (transaction.cpp), which take a savepoint's name.
#pragma once

namespace posesketch::sql {

// --- database.cpp: the schema and the settings
constexpr const char* kHasIndexStamp = "SELECT 1 FROM posesketch_meta WHERE key = 'index_stamp'";
constexpr const char* kHasIndexImages =
    "SELECT 1 FROM main.sqlite_schema WHERE type = 'table' AND name = 'segment_index_images'";
constexpr const char* kReadSchemaVersion = "SELECT value FROM posesketch_meta WHERE key = 'schema_version'";
constexpr const char* kHasMetaTable =
    "SELECT 1 FROM main.sqlite_schema WHERE type = 'table' AND name = 'posesketch_meta'";
constexpr const char* kReadIndexConfig = "SELECT value FROM posesketch_meta WHERE key = 'index_config'";
constexpr const char* kWriteIndexConfig =
    "INSERT OR REPLACE INTO posesketch_meta(key, value) VALUES ('index_config', ?)";

// --- ingest.cpp: what an import looks up before writing
// The clip whose file had this SHA-256.
constexpr const char* kClipWithContent = "SELECT clip_id FROM clips WHERE sha256 = ?";
// Whether any clip has this byte size (before hashing).
constexpr const char* kAnyClipOfByteSize = "SELECT 1 FROM clips WHERE byte_size = ? LIMIT 1";
constexpr const char* kNextClipId = "SELECT coalesce(max(clip_id), 0) + 1 FROM clips";
// What an import that skips a clip says of it.
constexpr const char* kDescribeClip =
    "SELECT c.name, c.source_path, k.up_axis, k.role_overrides FROM clips AS c "
    "JOIN skeletons AS k USING (skeleton_id) WHERE c.clip_id = ?";

// --- clip_writer.cpp: a clip's rows written and deleted
// OR FAIL: a row that breaks a constraint stops the statement without undoing
// its earlier rows, which spares SQLite a statement journal (a copy of every
// page each INSERT touches); the whole clip is rolled back on any error anyway.
// The prefixes take "(?, ?, ...), ..." for one or many rows (insert_sql).
constexpr const char* kInsertFramesPrefix = "INSERT OR FAIL INTO frames(clip_id, frame, channels) VALUES ";
constexpr const char* kInsertFrameVectorsPrefix = "INSERT OR FAIL INTO frame_vectors(clip_id, frame, vectors) VALUES ";
constexpr const char* kInsertFrameKeysPrefix =
    "INSERT OR FAIL INTO frame_keys(clip_id, frame, right_arm, left_arm, right_leg, left_leg, torso) VALUES ";
constexpr const char* kInsertSegmentsPrefix =
    "INSERT OR FAIL INTO segments(part, key, clip_id, start_frame, end_frame, directions) VALUES ";
constexpr const char* kInsertSegment =
    "INSERT OR FAIL INTO segments(part, key, clip_id, start_frame, end_frame, directions) "
    "VALUES (?, ?, ?, ?, ?, ?)";
// The skeleton row of a rig already stored.
constexpr const char* kFindSkeleton =
    "SELECT skeleton_id FROM skeletons WHERE signature = ? AND up_axis = ? AND role_overrides = ?";
constexpr const char* kNextSkeletonId = "SELECT coalesce(max(skeleton_id), 0) + 1 FROM skeletons";
constexpr const char* kInsertSkeleton =
    "INSERT INTO skeletons(skeleton_id, signature, up_axis, role_overrides, joint_count, "
    "channel_count, indexed, missing_roles) VALUES (?, ?, ?, ?, ?, ?, ?, ?)";
constexpr const char* kInsertJoint =
    "INSERT INTO joints(skeleton_id, joint_index, name, parent_index, offset_x, offset_y, "
    "offset_z, channels, first_channel, role) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)";
constexpr const char* kInsertClip =
    "INSERT INTO clips(clip_id, name, source_path, sha256, byte_size, frame_count, frame_time, "
    "skeleton_id) VALUES (?, ?, ?, ?, ?, ?, ?, ?)";
constexpr const char* kInsertClipWarning =
    "INSERT INTO clip_warnings(clip_id, seq, kind, line, message) VALUES (?, ?, ?, ?, ?)";
constexpr const char* kSkeletonOfClip = "SELECT skeleton_id FROM clips WHERE clip_id = ?";
constexpr const char* kSkeletonInUse = "SELECT 1 FROM clips WHERE skeleton_id = ? LIMIT 1";
// A clip's rows, and then its skeleton's when no other clip uses it.
constexpr const char* kDeleteClipRows[] = {
    "DELETE FROM frames WHERE clip_id = ?",        "DELETE FROM frame_vectors WHERE clip_id = ?",
    "DELETE FROM frame_keys WHERE clip_id = ?",    "DELETE FROM segments WHERE clip_id = ?",
    "DELETE FROM clip_warnings WHERE clip_id = ?", "DELETE FROM segment_index_images WHERE clip_id = ?",
    "DELETE FROM clips WHERE clip_id = ?"};
constexpr const char* kDeleteSkeletonRows[] = {"DELETE FROM joints WHERE skeleton_id = ?",
                                               "DELETE FROM skeletons WHERE skeleton_id = ?"};

// --- reindex.cpp: keys and segments made again
constexpr const char* kIndexedClips =
    "SELECT c.clip_id, c.frame_count, c.frame_time, k.up_axis FROM clips AS c "
    "JOIN skeletons AS k USING (skeleton_id) WHERE k.indexed ORDER BY c.clip_id";
// Every key and segment, before a re-index writes them again.
constexpr const char* kDeleteIndex = "DELETE FROM frame_keys; DELETE FROM segments;";
constexpr const char* kVectorsOfClip = "SELECT frame, vectors FROM frame_vectors WHERE clip_id = ? ORDER BY frame";

// --- segment_index_cache.cpp: the segments held in memory
// Every segment, read into memory (segment_index_cache.h).
constexpr const char* kAllSegments = "SELECT part, key, clip_id, start_frame, end_frame, directions FROM segments";
// The stamp that the triggers on segments move (schema.sql, "index stamp").
constexpr const char* kReadIndexStamp = "SELECT (SELECT value FROM posesketch_meta WHERE key = 'index_stamp')";
// What each of those triggers does, done once by an import for a long clip's
// segments, which it writes with the triggers off (clip_writer.cpp).
constexpr const char* kMoveIndexStamp = "UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'";

// --- index_images.cpp: the index kept as images (schema.sql, "index images")
// One row, 1 when the images are current (their stamp is the index stamp); no row without either.
constexpr const char* kIndexImagesCurrent =
    "SELECT i.value = s.value FROM posesketch_meta AS i, posesketch_meta AS s "
    "WHERE i.key = 'index_images_stamp' AND s.key = 'index_stamp'";
constexpr const char* kMarkIndexImagesCurrent =
    "INSERT OR REPLACE INTO posesketch_meta(key, value) "
    "SELECT 'index_images_stamp', value FROM posesketch_meta WHERE key = 'index_stamp'";
constexpr const char* kInsertIndexImage = "INSERT OR REPLACE INTO segment_index_images(clip_id, image) VALUES (?, ?)";
constexpr const char* kDeleteIndexImages = "DELETE FROM segment_index_images";
constexpr const char* kAllIndexImages = "SELECT clip_id, image FROM segment_index_images ORDER BY clip_id";
// How much the images hold, about: the clips and their frames (a clip's image
// has its frames' cells), to size the index's arrays before reading them.
constexpr const char* kIndexImagesSize = "SELECT count(*), total(frame_count) FROM clips";

// --- sketch_search.cpp: what a search reads beyond the segments
// Frames first..last of a clip, for scoring a row.
constexpr const char* kVectorsOfClipBetween =
    "SELECT frame, vectors FROM frame_vectors "
    "WHERE clip_id = ?1 AND frame BETWEEN ?2 AND ?3 ORDER BY frame";
constexpr const char* kClipTimeAndUpAxis =
    "SELECT c.frame_time, k.up_axis FROM clips AS c "
    "JOIN skeletons AS k ON k.skeleton_id = c.skeleton_id WHERE c.clip_id = ?1";

// --- stored_clip.cpp: a stored clip read back
constexpr const char* kJointsOfSkeleton =
    "SELECT joint_index, name, parent_index, offset_x, offset_y, offset_z, channels, first_channel, "
    "role FROM joints WHERE skeleton_id = ? ORDER BY joint_index";
constexpr const char* kStoredClip =
    "SELECT c.name, c.frame_count, c.frame_time, c.skeleton_id, s.up_axis, s.indexed, s.missing_roles, "
    "s.channel_count FROM clips AS c JOIN skeletons AS s USING (skeleton_id) WHERE c.clip_id = ?";
constexpr const char* kFrameAndVectors =
    "SELECT f.channels, v.vectors FROM frames AS f LEFT JOIN frame_vectors AS v USING (clip_id, frame) "
    "WHERE f.clip_id = ? AND f.frame = ?";

// --- bvh_export.cpp: a clip written back as BVH
// A clip's frames first..last, in order (bvh_export).
constexpr const char* kFramesOfClipBetween =
    "SELECT frame, channels FROM frames WHERE clip_id = ? AND frame BETWEEN ? AND ? ORDER BY frame";

}  // namespace posesketch::sql
