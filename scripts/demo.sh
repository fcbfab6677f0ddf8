#!/usr/bin/env bash
# The first thing to run. On a fresh machine: installs what the build needs,
# builds posesketch, writes the demo clips (no motion data of your own
# needed), imports them with posesketch-load and shows what the database
# holds, using the stock sqlite3 shell with the extension loaded. Then, when
# sketch_search is built in, finds clips by drawn stick figures, and writes
# a found pose and its clip as SVG pictures and a range of it as BVH.
#
# Re-running starts from fresh clips and a fresh database each time.
#   BUILD_DIR (default build)   DEMO_DIR (default out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
DEMO_DIR=${DEMO_DIR:-out/demo}
CLIPS="$DEMO_DIR/clips"
DB="$DEMO_DIR/demo.db"

section() { printf '\n== %s ==\n' "$*"; }
# The real sqlite3 shell, the extension loaded as a user would load it.
sql() { sqlite3 -bail -box "$DB" -cmd ".load $BUILD_DIR/posesketch" "$@"; }

section "Setup and build ($BUILD_DIR)"
mkdir -p "$DEMO_DIR"
scripts/setup-deps.sh
echo "building (log: $DEMO_DIR/build.log) ..."
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch posesketch-load posesketch-demo-clips \
  >"$DEMO_DIR/build.log" 2>&1 || { tail -n 40 "$DEMO_DIR/build.log"; echo "demo: build failed" >&2; exit 1; }
echo "built: $BUILD_DIR/posesketch.so, $BUILD_DIR/posesketch-load, $BUILD_DIR/posesketch-demo-clips"

section "Demo clips ($CLIPS)"
rm -rf "$CLIPS"
"$BUILD_DIR/posesketch-demo-clips" "$CLIPS"

section "Import ($DB)"
rm -f "$DB" "$DB-wal" "$DB-shm"
"$BUILD_DIR/posesketch-load" "$DB" "$CLIPS"/*.bvh

section "Clips"
sql "SELECT clip_id, name, frame_count AS frames, CAST(round(1.0 / frame_time) AS INTEGER) AS fps,
            printf('%.1f s', frame_count * frame_time) AS duration, byte_size AS bytes
     FROM clips ORDER BY clip_id;"

section "Skeleton mapping (role -> joint), shared by every demo clip"
sql "SELECT s.skeleton_id AS skeleton, s.indexed, j.role, j.name AS joint
     FROM joints AS j JOIN skeletons AS s USING (skeleton_id)
     WHERE j.role IS NOT NULL ORDER BY s.skeleton_id, j.joint_index;"

section "bone_vectors: t_pose, frame 0 (world space, cm; the performer's left is +x)"
sql "SELECT bone, printf('%7.2f', x) AS x, printf('%7.2f', y) AS y, printf('%7.2f', z) AS z
     FROM bone_vectors
     WHERE clip_id = (SELECT clip_id FROM clips WHERE name = 't_pose') AND frame = 0;"

section "bone_angles: side_kick at the kick's peak (theta 270 = the performer's right, phi 90 = horizontal)"
sql "WITH kick AS (SELECT clip_id FROM clips WHERE name = 'side_kick'),
          peak AS (SELECT frame FROM bone_angles, kick USING (clip_id)
                   WHERE bone = 'right_thigh' ORDER BY vertical_deg LIMIT 1)
     SELECT frame, bone, printf('%.1f', horizontal_deg) AS theta, printf('%.1f', vertical_deg) AS phi
     FROM bone_angles, kick USING (clip_id)
     WHERE frame = (SELECT frame FROM peak)
       AND bone IN ('right_thigh', 'right_shin', 'left_thigh', 'left_shin');"

section "part_keys: arms_raised, arms at the top (cells: theta1, phi1, theta2, phi2)"
sql "WITH c AS (SELECT clip_id FROM clips WHERE name = 'arms_raised')
     SELECT frame, part, key FROM part_keys, c USING (clip_id)
     WHERE frame = 60 ORDER BY part;"

section "Segments per part (runs of frames with one key)"
sql "SELECT p.name AS part, count(*) AS segments, count(DISTINCT s.key) AS distinct_keys,
            printf('%.1f', avg(s.end_frame - s.start_frame + 1)) AS avg_frames
     FROM segments AS s JOIN parts AS p USING (part)
     GROUP BY s.part ORDER BY s.part;"

if [[ -z $(sql -list "SELECT 1 FROM pragma_module_list WHERE name = 'sketch_search';") ]]; then
  section "Sketch search"
  echo "sketch_search is not in this build yet; skipping the sketch queries."
  exit 0
fi

# The example searches of sql/examples/, each a file a user can run as it is.
# Sketches: x to the viewer's right, y up; the figure faces the viewer, so its
# left side is drawn on the viewer's right (x > 0).
for example in t_pose arms_raised side_kick bow arms_only; do
  file=sql/examples/$example.sql
  section "sketch_search: $(head -n 1 "$file" | sed 's/^-- //')  [$file]"
  sqlite3 -bail "$DB" -cmd ".load $BUILD_DIR/posesketch" <"$file"
done

section "Pictures and export: pose_svg, motion_svg, bvh_export (files in $DEMO_DIR)"
sql "SELECT writefile('$DEMO_DIR/side_kick_pose.svg', pose_svg(clip_id, 47)) AS pose_svg_bytes,
            writefile('$DEMO_DIR/side_kick_clip.svg', motion_svg(clip_id, 0, frame_count - 1, '{\"poses\": 6}'))
              AS motion_svg_bytes,
            writefile('$DEMO_DIR/side_kick_40-90.bvh', bvh_export(clip_id, 40, 90)) AS bvh_export_bytes
     FROM clips WHERE name = 'side_kick';"
echo "open $DEMO_DIR/side_kick_pose.svg and side_kick_clip.svg in a browser, side_kick_40-90.bvh in any BVH reader"
