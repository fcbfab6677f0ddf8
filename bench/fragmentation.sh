#!/usr/bin/env bash
# How much near-vertical bones fragment the segments: segments per 1,000
# frames, per part, with the polar cap off and on. Imports the corpus once,
# then re-keys the same database with posesketch_reindex for every cap, so
# the numbers are exactly what an index built with those settings stores.
#
#   bench/fragmentation.sh            (BUILD_DIR=build, CORPUS=../shared/data/bvh)
#   CAPS="0 5 10 15 20 25" CONFIG='{"torso": {"vertical_deg": 30}}' bench/fragmentation.sh
#   PART_CAPS='{"torso": {"polar_cap_deg": 20}};{"left_arm": {"polar_cap_deg": 5}}' bench/fragmentation.sh
#
# CONFIG is applied before the caps (cell sizes to measure with). CAPS are
# caps shared by every part, one row each; PART_CAPS, separated by ';', are
# more rows of caps set part by part, each onto uncapped parts (default: the
# torso alone at 10°, 15° and 20°, and at 15° with the legs at 10° or 20°);
# each must be a non-empty JSON object. CLIP names the take whose torso
# segments are listed (default 02_01, the CMU walk).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
CORPUS=${CORPUS:-../shared/data/bvh}
CAPS=${CAPS:-"0 10 15 20"}
CONFIG=${CONFIG:-'{}'}
PART_CAPS=${PART_CAPS-'{"torso": {"polar_cap_deg": 10}};{"torso": {"polar_cap_deg": 15}};{"torso": {"polar_cap_deg": 20}};{"torso": {"polar_cap_deg": 15}, "right_leg": {"polar_cap_deg": 10}, "left_leg": {"polar_cap_deg": 10}};{"torso": {"polar_cap_deg": 15}, "right_leg": {"polar_cap_deg": 20}, "left_leg": {"polar_cap_deg": 20}}'}
CLIP=${CLIP:-02_01}

for tool in "$BUILD_DIR/posesketch-load" "$BUILD_DIR/posesketch.so"; do
  [[ -e "$tool" ]] || { echo "error: $tool not built (cmake --build $BUILD_DIR)" >&2; exit 2; }
done
command -v sqlite3 >/dev/null || { echo "error: the sqlite3 command-line shell is needed" >&2; exit 2; }

WORK=$(mktemp -d /tmp/posesketch-fragmentation-XXXXXX)
trap 'rm -rf "$WORK"' EXIT
DB="$WORK/corpus.db"
"$BUILD_DIR/posesketch-load" --quiet "$DB" "$CORPUS"

sql() { sqlite3 -batch -bail "$DB" ".load $BUILD_DIR/posesketch" "$@"; }
sql "SELECT posesketch_reindex('$CONFIG');" >/dev/null

echo "$(sql "SELECT count(*) || ' clips, ' || sum(frame_count) || ' frames' FROM clips;"); settings $CONFIG"
echo
echo "| polar cap | right_arm | left_arm | right_leg | left_leg | torso | all parts | torso segments of $CLIP (per take) |"
echo "|---|---|---|---|---|---|---|---|"
# A top-level cap is every part's, so each row starts from the stored cells
# with every part uncapped; one reindex per row.
rows=()
for cap in $CAPS; do rows+=("{\"polar_cap_deg\": $cap}"); done
IFS=';' read -r -a part_rows <<<"$PART_CAPS"
for row in "${part_rows[@]}"; do
  [[ -n "${row// /}" ]] && rows+=("{\"polar_cap_deg\": 0, ${row#*\{}")
done
for row in "${rows[@]}"; do
  sql "SELECT posesketch_reindex('$row');" >/dev/null
  sql "
    WITH frames AS (SELECT sum(frame_count) AS n FROM clips),
    per_part AS (SELECT part, count(*) AS segments FROM segments GROUP BY part),
    take AS (
      SELECT group_concat(file || ': ' || segments, ', ') AS text
      FROM (SELECT replace(c.source_path, '$CORPUS/', '') AS file,
                   (SELECT count(*) FROM segments AS s WHERE s.part = 4 AND s.clip_id = c.clip_id) AS segments
            FROM clips AS c WHERE c.name = '$CLIP' ORDER BY c.source_path)
    ),
    -- The caps as stored: the top-level one, and the parts that have their own.
    config AS (SELECT posesketch_index_config() AS json),
    own AS (
      SELECT group_concat(p.name || ' ' || json_extract(config.json, '\$.cells.' || p.name || '.polar_cap_deg') || '°', ', ') AS text
      FROM config, (SELECT 0 AS i, 'right_arm' AS name UNION ALL SELECT 1, 'left_arm' UNION ALL SELECT 2, 'right_leg'
                    UNION ALL SELECT 3, 'left_leg' UNION ALL SELECT 4, 'torso' ORDER BY 1) AS p
      WHERE json_extract(config.json, '\$.cells.' || p.name || '.polar_cap_deg') IS NOT NULL
    ),
    label AS (
      SELECT coalesce(own.text || ', others ', '') || json_extract(config.json, '\$.polar_cap_deg') || '°' AS text
      FROM own, config
    )
    SELECT printf('| %s | %s | %s | %s | %s | %s | %s | %s |', (SELECT text FROM label),
      (SELECT printf('%.1f', 1000.0 * segments / n) FROM per_part, frames WHERE part = 0),
      (SELECT printf('%.1f', 1000.0 * segments / n) FROM per_part, frames WHERE part = 1),
      (SELECT printf('%.1f', 1000.0 * segments / n) FROM per_part, frames WHERE part = 2),
      (SELECT printf('%.1f', 1000.0 * segments / n) FROM per_part, frames WHERE part = 3),
      (SELECT printf('%.1f', 1000.0 * segments / n) FROM per_part, frames WHERE part = 4),
      (SELECT printf('%.1f', 1000.0 * sum(segments) / n) FROM per_part, frames),
      (SELECT text FROM take));"
done
