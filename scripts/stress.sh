#!/usr/bin/env bash
# The figures of the README's reliability section, on the shared corpus
# (../shared/data/bvh): a loader killed (SIGKILL) KILLS times at random
# moments of an import, the database checked after each kill and completed
# at the end; then LOADERS loaders at once on one new database, two readers
# searching all the while. Prints what held; exits 1 if anything did not.
#   scripts/stress.sh [KILLS (default 30)] [LOADERS (default 4)]
#   BUILD_DIR (default build), WORK_DIR (default a new temporary directory)
set -euo pipefail
cd "$(dirname "$0")/.."
kills=${1:-30}
loaders=${2:-4}
BUILD_DIR=${BUILD_DIR:-build}
corpus=../shared/data/bvh
[[ -d $corpus ]] || { echo "stress: $corpus not found" >&2; exit 1; }
scripts/build.sh --target posesketch posesketch-load >/dev/null
load="$BUILD_DIR/posesketch-load"
work=${WORK_DIR:-$(mktemp -d)}
mkdir -p "$work"
failed=0
fail() { echo "stress: $*" >&2; failed=1; }

# What must hold whatever happened to the writers: SQLite's own check, every
# clip whole, nothing left of a clip that is not there, no content twice.
check() {
  local db=$1 found
  [[ -f $db ]] || return 0
  found=$(sqlite3 "$db" "PRAGMA integrity_check" | grep -v '^ok$' || true)
  [[ -z $found ]] || { fail "$db: integrity_check: $found"; return; }
  [[ $(sqlite3 "$db" "SELECT count(*) FROM sqlite_schema WHERE name = 'clips'") == 1 ]] || return 0
  found=$(sqlite3 "$db" "
    SELECT 'clip ' || clip_id || ' has ' || (SELECT count(*) FROM frames f WHERE f.clip_id = c.clip_id) || ' frames of ' || frame_count
      FROM clips c WHERE frame_count <> (SELECT count(*) FROM frames f WHERE f.clip_id = c.clip_id);
    SELECT 'clip ' || clip_id || ' lacks vectors' FROM clips c JOIN skeletons k USING (skeleton_id)
      WHERE k.indexed AND frame_count <> (SELECT count(*) FROM frame_vectors v WHERE v.clip_id = c.clip_id);
    SELECT 'clip ' || c.clip_id || ' part ' || p.part || ' is not covered by its segments'
      FROM clips c JOIN skeletons k USING (skeleton_id), parts p WHERE k.indexed AND c.frame_count <>
      (SELECT coalesce(sum(end_frame - start_frame + 1), 0) FROM segments s WHERE s.clip_id = c.clip_id AND s.part = p.part);
    SELECT 'rows of clips that are not there: ' || count(*) FROM (SELECT clip_id FROM frames UNION ALL SELECT clip_id FROM segments)
      WHERE clip_id NOT IN (SELECT clip_id FROM clips) HAVING count(*) > 0;
    SELECT 'content twice: ' || sha256 FROM clips GROUP BY sha256 HAVING count(*) > 1;")
  [[ -z $found ]] || fail "$db: $found"
}

files=$(find "$corpus" -name '*.bvh' | wc -l)
distinct=$(find "$corpus" -name '*.bvh' -exec sha256sum {} + | cut -c1-64 | sort -u | wc -l)
echo "stress: corpus of $files files ($distinct distinct contents), work in $work"

# ---- kills ----------------------------------------------------------------
db="$work/killed.db"
rm -f "$db" "$db-wal" "$db-shm"
# How long a whole import takes here: the kills fall anywhere within it.
start=$(date +%s.%N)
"$load" --quiet --jobs 2 "$db" "$corpus"
span=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
landed=0
for ((k = 1; k <= kills; ++k)); do
  # A database that holds every clip starts over, so that each kill meets an
  # import; the kill falls within the time the clips still missing take.
  have=$(sqlite3 "$db" "SELECT count(*) FROM clips" 2>/dev/null || echo 0)
  if [[ $have == "$distinct" ]]; then
    rm -f "$db" "$db-wal" "$db-shm"
    have=0
  fi
  "$load" --quiet --jobs 2 "$db" "$corpus" >/dev/null 2>&1 &
  pid=$!
  sleep "$(awk -v s="$RANDOM" -v span="$span" -v left="$((distinct - have))" -v all="$distinct" \
             'BEGIN { srand(s); printf "%.2f", 0.02 + span * left / all * rand() }')"
  if kill -9 "$pid" 2>/dev/null; then landed=$((landed + 1)); fi
  wait "$pid" 2>/dev/null || true
  check "$db"
done
"$load" --quiet "$db" "$corpus" || fail "the run after the kills failed"
check "$db"
clips=$(sqlite3 "$db" "SELECT count(*) FROM clips")
[[ $clips == "$distinct" ]] || fail "after the kills: $clips clips, expected $distinct"
echo "stress: $landed of $kills kills landed during an import (of ${span} s); every database whole after each; then $clips clips"

# ---- concurrent loaders and readers -----------------------------------------
db="$work/concurrent.db"
rm -f "$db" "$db-wal" "$db-shm"
search="SELECT count(*) FROM sketch_search('{\"pelvis\": [0, 0], \"neck\": [0, 1], \"head\": [0, 2]}', '{\"limit\": 100000}')"
pids=()
for ((n = 0; n < loaders; ++n)); do
  if ((n % 2)); then paths=$(ls -d "$corpus"/*/ | sort -r); else paths=$corpus; fi
  # shellcheck disable=SC2086
  "$load" --jobs $((n % 3)) "$db" $paths >"$work/loader$n.out" 2>"$work/loader$n.err" &
  pids+=($!)
done
touch "$work/loading"
readers=()
for r in 1 2; do
  ( searches=0; errors=0
    while [[ -e $work/loading ]]; do
      if sqlite3 "$db" ".timeout 10000" ".load $BUILD_DIR/posesketch" "$search" >/dev/null 2>"$work/reader$r.err"; then
        searches=$((searches + 1))
      elif [[ $(sqlite3 "$db" "SELECT count(*) FROM sqlite_schema WHERE name = 'segments'" 2>/dev/null) == 1 ]]; then
        errors=$((errors + 1)); cat "$work/reader$r.err" >&2
      fi
    done
    echo "$searches $errors" >"$work/reader$r.count" ) &
  readers+=($!)
done
imported=0
for ((n = 0; n < loaders; ++n)); do
  wait "${pids[n]}" || fail "loader $n exited $?: $(head -c 300 "$work/loader$n.err")"
  imported=$((imported + $(sed -n 's/^imported \([0-9]*\),.*/\1/p' "$work/loader$n.out")))
done
rm -f "$work/loading"
wait "${readers[@]}"
read -r s1 e1 <"$work/reader1.count"
read -r s2 e2 <"$work/reader2.count"
((e1 + e2 == 0)) || fail "readers failed $((e1 + e2)) times"
check "$db"
clips=$(sqlite3 "$db" "SELECT count(*) FROM clips")
[[ $clips == "$distinct" && $imported == "$distinct" ]] || fail "$loaders loaders: $clips clips, $imported imported, expected $distinct"
echo "stress: $loaders loaders at once imported $imported files once each ($clips clips), $((s1 + s2)) searches by 2 readers meanwhile, $((e1 + e2)) failed"
[[ -n ${WORK_DIR:-} ]] || rm -rf "$work"
exit $failed
