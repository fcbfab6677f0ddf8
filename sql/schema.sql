-- posesketch database schema, version 4 (2 added segments.directions; 3 keeps
-- their cell 0 for a bone without a direction, which the shape score reads;
-- 4 adds clip_warnings, and nothing else: a version-3 database is read as it
-- is, and upgraded in place by the first import into it).
--
-- Storage (what came from the BVH files), features (derived vectors, checkable
-- against forward kinematics) and index (keys and segments, rebuilt by
-- posesketch_reindex) are kept in separate tables, as FTS5 keeps storage,
-- index and query apart. The extension creates this schema in an empty
-- database and refuses a database of any other schema_version than 3 or 4.

CREATE TABLE posesketch_meta(
  key   TEXT PRIMARY KEY,
  value ANY
) WITHOUT ROWID;
-- Rows: ('schema_version', 4), inserted below; ('index_config', canonical JSON of the settings
-- the current index was built with: cell sizes, min segment duration, polar cap);
-- ('index_stamp', a count of the index's changes; see "index stamp" below);
-- ('index_images_stamp', the index_stamp at which segment_index_images was last whole; "index images").
INSERT INTO posesketch_meta VALUES ('schema_version', 4);

-- Fixed vocabularies, so that SQL can name what the index stores as numbers.
CREATE TABLE parts(
  part INTEGER PRIMARY KEY,   -- 0..4
  name TEXT NOT NULL UNIQUE
);
INSERT INTO parts VALUES (0,'right_arm'),(1,'left_arm'),(2,'right_leg'),(3,'left_leg'),(4,'torso');

CREATE TABLE bones(
  bone INTEGER PRIMARY KEY,   -- 0..9, METHOD §1 order
  name TEXT NOT NULL UNIQUE,
  part INTEGER NOT NULL REFERENCES parts
);
INSERT INTO bones VALUES
  (0,'right_upper_arm',0),(1,'right_forearm',0),(2,'left_upper_arm',1),(3,'left_forearm',1),
  (4,'right_thigh',2),(5,'right_shin',2),(6,'left_thigh',3),(7,'left_shin',3),
  (8,'torso',4),(9,'head',4);

-- ---- storage ---------------------------------------------------------------

-- One row per distinct rig (hierarchy + up axis + role overrides).
CREATE TABLE skeletons(
  skeleton_id    INTEGER PRIMARY KEY,
  signature      TEXT NOT NULL,             -- digest of names, parents, offsets, channels
  up_axis        TEXT NOT NULL CHECK (up_axis IN ('y','z')),
  role_overrides TEXT NOT NULL DEFAULT '{}', -- JSON {role: joint name} given by the user
  joint_count    INTEGER NOT NULL,          -- including End Sites
  channel_count  INTEGER NOT NULL,
  indexed        INTEGER NOT NULL,          -- 1 when all fifteen roles are mapped
  missing_roles  TEXT,                      -- comma-separated roles in role order, NULL when indexed
  UNIQUE (signature, up_axis, role_overrides)
);

CREATE TABLE joints(
  skeleton_id   INTEGER NOT NULL REFERENCES skeletons,
  joint_index   INTEGER NOT NULL,           -- file order; parents come first
  name          TEXT,                       -- NULL for an End Site
  parent_index  INTEGER,                    -- NULL for the root
  offset_x      REAL NOT NULL,
  offset_y      REAL NOT NULL,
  offset_z      REAL NOT NULL,
  channels      TEXT NOT NULL,              -- e.g. 'Xposition Yposition Zposition Zrotation Xrotation Yrotation'
  first_channel INTEGER NOT NULL,           -- index of its first value in a frame's channel row
                                            -- (End Sites: where the next joint's values start)
  role          TEXT,                       -- METHOD §1 role ('left_wrist'), comma-separated when a
                                            -- joint holds several, NULL if none
  PRIMARY KEY (skeleton_id, joint_index)
) WITHOUT ROWID;

CREATE TABLE clips(
  clip_id     INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,                -- file name without .bvh
  source_path TEXT NOT NULL,                -- as given to the loader or bvh_import()
  sha256      TEXT NOT NULL UNIQUE,         -- of the file's bytes
  byte_size   INTEGER NOT NULL,
  frame_count INTEGER NOT NULL,
  frame_time  REAL NOT NULL,                -- seconds per frame
  skeleton_id INTEGER NOT NULL REFERENCES skeletons
);
CREATE INDEX clips_by_byte_size ON clips(byte_size);

-- What an import accepted but found odd in a clip, in the order
-- posesketch-load prints them ("path:line: warning: message"). kind is one of
-- 'named_end_site' (a name after End Site, ignored), 'extra_frame_row' (one row
-- more than Frames: announces, ignored), 'up_axis' (a forced up axis the
-- skeleton disagrees with, or one it cannot tell), 'straight_limb' (an arm or
-- leg whose two bones stay in line in nearly every frame: check the rig
-- mapping). The version-3 upgrade creates this table from this statement.
CREATE TABLE clip_warnings(
  clip_id INTEGER NOT NULL,
  seq     INTEGER NOT NULL,                 -- 0-based, the order they were found in
  kind    TEXT NOT NULL,
  line    INTEGER,                          -- line of the file, NULL for the whole clip
  message TEXT NOT NULL,
  PRIMARY KEY (clip_id, seq)
) WITHOUT ROWID;

-- Raw channel values of every frame, exactly as parsed, so that a frame range
-- can be exported again (posesketch_frame_values(channels) gives them as a
-- JSON array). Blob: a tag byte, then the values in the smallest of:
--   1  decimal: a byte d (0..9), then per value a LEB128 varint of
--      (|m| << 1) | sign, the value being ±(|m| / 10^d), divided in double
--      precision. Used when every value has at most d decimals, as in rows
--      written with a fixed number of them ("11.077051 -0.564972 0.000000").
--   4  float32, little-endian, when every value v survives the round trip:
--      the shortest text of (float)v parses, as a double, back to exactly v.
--      That holds for any value written with up to six significant digits
--      ("93.523", "-2.47945e-15"), though such a value is rarely a float
--      itself; so a float32 is read back by writing it in its shortest form
--      and parsing that as a double.
--   8  float64, little-endian, otherwise.
-- Every form reads back to exactly the parsed values, signs of zero included.
CREATE TABLE frames(
  clip_id  INTEGER NOT NULL,
  frame    INTEGER NOT NULL,                -- 0-based
  channels BLOB NOT NULL,
  PRIMARY KEY (clip_id, frame)
) WITHOUT ROWID;

-- ---- features --------------------------------------------------------------

-- Per frame: the root vector r, then the ten bone vectors (METHOD §1), world
-- space, as 33 little-endian float32 (r.xyz, bone0.xyz, ..., bone9.xyz).
-- Absent for clips whose skeleton is not indexed.
CREATE TABLE frame_vectors(
  clip_id INTEGER NOT NULL,
  frame   INTEGER NOT NULL,
  vectors BLOB NOT NULL,
  PRIMARY KEY (clip_id, frame)
) WITHOUT ROWID;

-- ---- index -----------------------------------------------------------------

-- Per frame, the packed key of each part: four 9-bit cells, θ1 highest
-- (key >> 27, (key >> 18) & 511, (key >> 9) & 511, key & 511).
CREATE TABLE frame_keys(
  clip_id   INTEGER NOT NULL,
  frame     INTEGER NOT NULL,
  right_arm INTEGER NOT NULL,
  left_arm  INTEGER NOT NULL,
  right_leg INTEGER NOT NULL,
  left_leg  INTEGER NOT NULL,
  torso     INTEGER NOT NULL,
  PRIMARY KEY (clip_id, frame)
) WITHOUT ROWID;

-- Maximal runs of frames of one clip in which one part keeps one key
-- (METHOD §3), shorter runs than the configured minimum left out. The primary
-- key is the lookup order of sketch_search: (part, key), then time.
-- directions holds, frame by frame, the cell of each of the part's two bones'
-- direction projected on the body's frontal plane, the circle cut into 65536
-- cells (core/shape_score.h; view segment_directions): what the shape
-- ranking scores frames with, without reading their vectors.
CREATE TABLE segments(
  part        INTEGER NOT NULL,             -- parts.part
  key         INTEGER NOT NULL,             -- packed as in frame_keys
  clip_id     INTEGER NOT NULL,
  start_frame INTEGER NOT NULL,             -- 0-based
  end_frame   INTEGER NOT NULL,             -- inclusive
  directions  BLOB NOT NULL,                -- per frame the two bones' cells, little-endian uint16 each
  PRIMARY KEY (part, key, clip_id, start_frame)
) WITHOUT ROWID;

-- begin: index stamp
-- A number that moves on with every change of the index: a row of segments
-- written or deleted, the index settings written. Two connections that read
-- the same stamp from the same database file read the same index, so a
-- process keeps one copy of it in memory for all its connections
-- (extension/segment_index_cache.h). The triggers move it in the transaction
-- of the change, whoever writes, SQL typed by hand included. (An import writes
-- a long clip's segments with the triggers off and moves it once itself, in
-- the same transaction: its value counts changes, not rows.) A database made
-- before the stamp (version 3, or 4 from before it) gets this section from the
-- first import or reindex into it; it may run twice (two writers adding it at once).
-- A stamp added again starts again from 0: index images (below) made at an
-- earlier stamp could meet their number again, so they are stale from here.
DELETE FROM posesketch_meta WHERE key = 'index_images_stamp';
INSERT OR IGNORE INTO posesketch_meta VALUES ('index_stamp', 0);
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_segment_insert AFTER INSERT ON segments
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_segment_delete AFTER DELETE ON segments
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_segment_update AFTER UPDATE ON segments
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_settings_insert AFTER INSERT ON posesketch_meta WHEN NEW.key = 'index_config'
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_settings_update AFTER UPDATE ON posesketch_meta WHEN NEW.key = 'index_config'
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
-- end: index stamp

-- begin: index images
-- The in-memory index of sketch_search (core/index/segment_index.h) kept as
-- bytes, one image per clip with segments (core/index/segment_index_image.h:
-- its segments with their arcs, its frames' direction cells, a checksum), so
-- that a new connection loads it with a few large reads instead of building
-- it from every row of segments. Written in the transaction of the segments
-- they describe, by every import and by posesketch_reindex; derived data,
-- never the source of an answer on its own: posesketch_meta
-- 'index_images_stamp' is the index_stamp at which they were last made
-- whole, and a reader that finds another stamp builds the index from the
-- segments instead. Any write of segments or of the settings moves the stamp
-- (above), and so does any write of an image (below), whoever writes: an edit
-- by hand makes the images stale until the next import or reindex makes them
-- whole again. Added to a database made before them by the first import or
-- reindex into it, as the stamp is; it may run twice.
CREATE TABLE IF NOT EXISTS segment_index_images(
  clip_id INTEGER PRIMARY KEY,
  image   BLOB NOT NULL
);
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_image_insert AFTER INSERT ON segment_index_images
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_image_delete AFTER DELETE ON segment_index_images
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
CREATE TRIGGER IF NOT EXISTS posesketch_stamp_image_update AFTER UPDATE ON segment_index_images
BEGIN UPDATE posesketch_meta SET value = value + 1 WHERE key = 'index_stamp'; END;
-- end: index images

-- ---- views -----------------------------------------------------------------

-- Keys as text, '2,1,0,1' (θ1, φ1, θ2, φ2 cells). Plain SQL: no extension needed.
CREATE VIEW part_keys(clip_id, frame, part, key) AS
  SELECT clip_id, frame, 'right_arm', printf('%d,%d,%d,%d', right_arm >> 27, (right_arm >> 18) & 511, (right_arm >> 9) & 511, right_arm & 511) FROM frame_keys
  UNION ALL
  SELECT clip_id, frame, 'left_arm', printf('%d,%d,%d,%d', left_arm >> 27, (left_arm >> 18) & 511, (left_arm >> 9) & 511, left_arm & 511) FROM frame_keys
  UNION ALL
  SELECT clip_id, frame, 'right_leg', printf('%d,%d,%d,%d', right_leg >> 27, (right_leg >> 18) & 511, (right_leg >> 9) & 511, right_leg & 511) FROM frame_keys
  UNION ALL
  SELECT clip_id, frame, 'left_leg', printf('%d,%d,%d,%d', left_leg >> 27, (left_leg >> 18) & 511, (left_leg >> 9) & 511, left_leg & 511) FROM frame_keys
  UNION ALL
  SELECT clip_id, frame, 'torso', printf('%d,%d,%d,%d', torso >> 27, (torso >> 18) & 511, (torso >> 9) & 511, torso & 511) FROM frame_keys;

CREATE VIEW part_segments(part, key, clip_id, start_frame, end_frame, frame_count) AS
  SELECT p.name, printf('%d,%d,%d,%d', s.key >> 27, (s.key >> 18) & 511, (s.key >> 9) & 511, s.key & 511),
         s.clip_id, s.start_frame, s.end_frame, s.end_frame - s.start_frame + 1
  FROM segments AS s JOIN parts AS p USING (part);

-- Each frame's direction cell per bone, from the segments, with the range
-- of angles it stands for: the bone's projection on the frontal plane,
-- counter-clockwise from the body's left, lies in [low_deg, high_deg), and the
-- shape score measures the drawn bone against middle_deg. A bone seen end-on
-- has cell 0 and NULL angles (it scores 90° against any drawing); the
-- directions of cell 0 are kept in cell 1. Plain SQL: the blob's bytes are
-- read through hex().
CREATE VIEW segment_directions(clip_id, frame, part, bone, cell, low_deg, high_deg, middle_deg) AS
  WITH cells AS (
    SELECT s.clip_id, k.frame, s.part, b.name AS bone,
           hex(substr(s.directions, 4 * (k.frame - s.start_frame) + 2 * (b.bone % 2) + 1, 2)) AS h
    FROM segments AS s
    JOIN frame_keys AS k ON k.clip_id = s.clip_id AND k.frame BETWEEN s.start_frame AND s.end_frame
    JOIN bones AS b ON b.part = s.part),
  numbered AS (  -- h is the low byte's two hex digits, then the high byte's
    SELECT *, ((instr('0123456789ABCDEF', substr(h, 3, 1)) - 1) * 16 + instr('0123456789ABCDEF', substr(h, 4, 1)) - 1) * 256
              + (instr('0123456789ABCDEF', substr(h, 1, 1)) - 1) * 16 + instr('0123456789ABCDEF', substr(h, 2, 1)) - 1 AS cell
    FROM cells)
  SELECT n.clip_id, n.frame, p.name, n.bone, n.cell,
         CASE WHEN n.cell = 0 THEN NULL WHEN n.cell = 1 THEN 0.0 ELSE n.cell * (360.0 / 65536) END,
         CASE WHEN n.cell = 0 THEN NULL ELSE (n.cell + 1) * (360.0 / 65536) END,
         CASE WHEN n.cell = 0 THEN NULL ELSE (n.cell + 0.5) * (360.0 / 65536) END
  FROM numbered AS n JOIN parts AS p USING (part);

-- The views below decode frame_vectors and need the extension loaded
-- (posesketch_float reads the i-th float32 of a blob; posesketch_horizontal_deg
-- and posesketch_vertical_deg compute METHOD §2's angles of one bone, given by
-- number or name, from the stored vectors and the skeleton's up axis).
CREATE VIEW root_vectors(clip_id, frame, x, y, z) AS
  SELECT clip_id, frame, posesketch_float(vectors, 0), posesketch_float(vectors, 1), posesketch_float(vectors, 2)
  FROM frame_vectors;

CREATE VIEW bone_vectors(clip_id, frame, bone, x, y, z) AS
  SELECT v.clip_id, v.frame, b.name,
         posesketch_float(v.vectors, 3 + 3 * b.bone),
         posesketch_float(v.vectors, 4 + 3 * b.bone),
         posesketch_float(v.vectors, 5 + 3 * b.bone)
  FROM frame_vectors AS v, bones AS b;

CREATE VIEW bone_angles(clip_id, frame, bone, horizontal_deg, vertical_deg) AS
  SELECT v.clip_id, v.frame, b.name,
         posesketch_horizontal_deg(v.vectors, b.bone, k.up_axis),
         posesketch_vertical_deg(v.vectors, b.bone, k.up_axis)
  FROM frame_vectors AS v
  JOIN clips AS c ON c.clip_id = v.clip_id
  JOIN skeletons AS k ON k.skeleton_id = c.skeleton_id,
  bones AS b;
