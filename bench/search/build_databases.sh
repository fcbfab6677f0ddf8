#!/usr/bin/env bash
# Builds the search benchmark's databases: the shared corpus imported COPIES
# times by the real loader, each copy under new names (name~cNNN.bvh) and with
# NNN trailing newlines, so that its bytes (and so its content hash) differ and
# the loader does not skip it; the reader ignores trailing whitespace.
#
#   bench/search/build_databases.sh LOADER CORPUS WORK_DIR LOADER_MAX COPIES...
#
# Copies beyond LOADER_MAX are not parsed again: the rows of the first
# LOADER_MAX copies are duplicated in SQL under new clip ids, names and
# hashes, which gives the same frames, vectors, keys and segments the loader
# would write, in a fraction of its time (a copy takes the loader 15 to 80 s on
# two shared cores, into a database that grows with every copy). Prints one database path per COPIES value. A
# database is kept in WORK_DIR as db-<COPIES>x.db with a .done marker and
# reused by later runs while its schema version is the one sql/schema.sql
# writes; a larger one starts as a copy of the largest smaller one already
# built.
set -euo pipefail
LOADER=$1 CORPUS=$2 WORK=$3 LOADER_MAX=$4
shift 4
mkdir -p "$WORK"
mapfile -t FILES < <(cd "$CORPUS" && find . -name '*.bvh' | LC_ALL=C sort)
# The process substitution hides a failure: an empty list is one.
((${#FILES[@]})) || { echo "build_databases.sh: no .bvh files under $CORPUS" >&2; exit 1; }
SCHEMA_VERSION=$(sed -n "s/^INSERT INTO posesketch_meta VALUES ('schema_version', \([0-9]*\));/\1/p" \
  "$(dirname "$0")/../../sql/schema.sql")
[[ -n $SCHEMA_VERSION ]] || { echo "build_databases.sh: no schema_version in sql/schema.sql" >&2; exit 1; }

# Markers of databases written by an older schema go: those are built again.
for done in "$WORK"/db-*x.db.done; do
  [[ -e $done ]] || continue
  version=$(sqlite3 "${done%.done}" "SELECT value FROM posesketch_meta WHERE key = 'schema_version'" 2>/dev/null || true)
  [[ $version == "$SCHEMA_VERSION" ]] || rm -f "$done"
done

import_copy() {  # database, copy number
  local db=$1 n=$2 dir="$WORK/copy"
  rm -rf "$dir"
  local f out
  for f in "${FILES[@]}"; do
    out="$dir/${f%.bvh}~c$(printf '%03d' "$n").bvh"
    mkdir -p "$(dirname "$out")"
    { cat "$CORPUS/$f"; printf "%${n}s" '' | tr ' ' '\n'; } >"$out"
  done
  "$LOADER" --jobs 2 --quiet "$db" "$dir"
  rm -rf "$dir"
}

duplicate_copy() {  # database, copy number: copy n is copy ((n-1) % LOADER_MAX) + 1 again
  local db=$1 n=$2
  local source=$(( (n - 1) % LOADER_MAX + 1 ))
  local tag=$(printf '~c%03d' "$n") from=$(printf '~c%03d' "$source")
  sqlite3 "$db" <<SQL
.bail on
BEGIN;
CREATE TEMP TABLE source AS
  SELECT clip_id AS old_id, (SELECT max(clip_id) FROM clips) + row_number() OVER (ORDER BY clip_id) AS new_id
  FROM clips WHERE name LIKE '%$from';
INSERT INTO clips(clip_id, name, source_path, sha256, byte_size, frame_count, frame_time, skeleton_id)
  SELECT s.new_id, replace(c.name, '$from', '$tag'), replace(c.source_path, '$from', '$tag'),
         c.sha256 || '$tag', c.byte_size, c.frame_count, c.frame_time, c.skeleton_id
  FROM clips AS c JOIN source AS s ON s.old_id = c.clip_id;
INSERT INTO frames SELECT s.new_id, f.frame, f.channels FROM frames AS f JOIN source AS s ON s.old_id = f.clip_id;
INSERT INTO frame_vectors SELECT s.new_id, v.frame, v.vectors FROM frame_vectors AS v JOIN source AS s ON s.old_id = v.clip_id;
INSERT INTO frame_keys SELECT s.new_id, k.frame, k.right_arm, k.left_arm, k.right_leg, k.left_leg, k.torso
  FROM frame_keys AS k JOIN source AS s ON s.old_id = k.clip_id;
INSERT INTO segments SELECT g.part, g.key, s.new_id, g.start_frame, g.end_frame, g.directions
  FROM segments AS g JOIN source AS s ON s.old_id = g.clip_id;
COMMIT;
SQL
}

# A database kept from before the index stamp (sql/schema.sql's section
# "index stamp") gets it, as an import would add it, so that its connections
# share one index as a new database's do.
add_index_stamp() {
  [[ $(sqlite3 "$1" "SELECT count(*) FROM posesketch_meta WHERE key = 'index_stamp'") == 0 ]] || return 0
  sed -n '/^-- begin: index stamp$/,/^-- end: index stamp$/p' "$(dirname "$0")/../../sql/schema.sql" | sqlite3 "$1"
}

# A database whose index images are not current (schema.sql's section "index
# images": copies duplicated in SQL, or a database kept from before them)
# gets them from a re-index with its own settings, which writes the same
# segments again: its connections then load the index as an imported
# database's do (a few seconds a million frames).
add_index_images() {
  local current
  current=$(sqlite3 "$1" "SELECT i.value = s.value FROM posesketch_meta AS i, posesketch_meta AS s
                         WHERE i.key = 'index_images_stamp' AND s.key = 'index_stamp'")
  [[ $current == 1 ]] && return 0
  "$LOADER" --reindex '{}' "$1" >&2
}

for copies in "$@"; do
  db="$WORK/db-${copies}x.db"
  if [[ ! -f $db.done ]]; then
    have=0
    for old in "$WORK"/db-*x.db.done; do
      [[ -e $old ]] || continue
      c=${old##*/db-}; c=${c%x.db.done}
      if ((c < copies && c > have)); then have=$c; fi
    done
    rm -f "$db" "$db-wal" "$db-shm"
    if ((have > 0)); then cp "$WORK/db-${have}x.db" "$db"; fi
    start=$(date +%s)
    for ((n = have + 1; n <= copies && n <= LOADER_MAX; n++)); do
      import_copy "$db" "$n"
      printf 'bench: %s: copy %d of %d imported (%ds)\n' "${db##*/}" "$n" "$copies" $(($(date +%s) - start)) >&2
    done
    for ((n = (have > LOADER_MAX ? have : LOADER_MAX) + 1; n <= copies; n++)); do
      duplicate_copy "$db" "$n"
      printf 'bench: %s: copy %d of %d duplicated (%ds)\n' "${db##*/}" "$n" "$copies" $(($(date +%s) - start)) >&2
    done
    touch "$db.done"
  fi
  add_index_stamp "$db"
  add_index_images "$db"
  echo "$db"
done
