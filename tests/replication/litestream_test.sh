#!/usr/bin/env bash
# ctest's replication.litestream: a library database replicated by
# Litestream (npm's @flydotio/litestream-linux-x64, installed by the fixture
# "tools") to a file replica while posesketch-load imports into it, on one
# machine standing for two nodes:
#  - the ingest node: an empty database in WAL mode, `litestream replicate`
#    running beside it, posesketch-load importing the demo clips in two
#    batches;
#  - the search node: after each batch, `litestream restore` into a new file
#    renamed over its copy (how Litestream 0.3 follows: it has no follow mode),
#    opened read-only by the sqlite3 shell with the extension loaded.
# After each batch the search node's answers are the ingest node's, row for
# row and column for column (the example searches of sql/examples/ and three
# searches with every column and every result), and so is every table's
# content (.dump). Bounded: every wait gives up after WAIT_S seconds.
#
#   tests/replication/litestream_test.sh BUILD_DIR
set -euo pipefail
BUILD=$(cd "$1" && pwd)
SOURCE=$(cd "$(dirname "$0")/../.." && pwd)
LITESTREAM=$BUILD/node/tools/node_modules/@flydotio/litestream-linux-x64/litestream
WAIT_S=${WAIT_S:-20}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/posesketch-litestream-XXXXXX")
INGEST=$WORK/ingest/library.db
SEARCH=$WORK/search/library.db
REPLICA=$WORK/replica
litestream_pid=
cleanup() {
  if [[ -n $litestream_pid ]]; then kill "$litestream_pid" 2>/dev/null || true; wait "$litestream_pid" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() { echo "replication.litestream: $*" >&2; [[ -f $WORK/litestream.log ]] && tail -n 20 "$WORK/litestream.log" >&2; exit 1; }
say() { echo "replication.litestream: $*"; }
[[ -x $LITESTREAM ]] || fail "no Litestream at $LITESTREAM (the fixture tools.setup installs it)"
say "$("$LITESTREAM" version)"

mkdir -p "$WORK/ingest" "$WORK/search"
"$BUILD/posesketch-demo-clips" "$WORK/clips" >/dev/null
clips=("$WORK"/clips/*.bvh)
cat >"$WORK/litestream.yml" <<YAML
dbs:
  - path: $INGEST
    monitor-interval: 100ms
    replicas:
      - type: file
        path: $REPLICA
        sync-interval: 100ms
YAML

# waits until the command "$@" succeeds, WAIT_S at most; says how long it took.
wait_for() {
  local what=$1 start=$EPOCHREALTIME
  shift
  until "$@"; do
    awk -v s="$start" -v n="$EPOCHREALTIME" -v w="$WAIT_S" 'BEGIN { exit !(n - s < w) }' \
      || fail "gave up after ${WAIT_S} s waiting for $what"
    sleep 0.1
  done
  say "$what: $(awk -v s="$start" -v n="$EPOCHREALTIME" 'BEGIN { printf "%.2f", n - s }') s"
}
replica_started() { compgen -G "$REPLICA/generations/*/snapshots/*" >/dev/null; }
ingest_sql() { sqlite3 -bail "$INGEST" -cmd ".load $BUILD/posesketch" "$@"; }
search_sql() { sqlite3 -bail -readonly "$SEARCH" -cmd ".load $BUILD/posesketch" "$@"; }
clip_count() { sqlite3 -readonly "$1" "SELECT count(*) FROM clips" 2>/dev/null || echo none; }

# The search node's turn: restore the newest state into a new file, and
# rename it over the old copy once it holds every clip the ingest node has.
restored_all() {
  rm -f "$SEARCH.new"
  "$LITESTREAM" restore -config "$WORK/litestream.yml" -o "$SEARCH.new" "$INGEST" >>"$WORK/restore.log" 2>&1 \
    && [[ $(clip_count "$SEARCH.new") == $(clip_count "$INGEST") ]]
}
follow() {
  wait_for "the replica to hold all $(clip_count "$INGEST") clips" restored_all
  mv "$SEARCH.new" "$SEARCH"
}

# Every search with every column, on both nodes, must print the same.
searches() {
  local run=$1 out=$2
  for example in "$SOURCE"/sql/examples/*.sql; do
    sed '/^\.mode/d' "$example" | $run
  done >"$out"
  for sketch in \
      '{"head":[0,175],"neck":[0,150],"pelvis":[0,100],"left_shoulder":[15,145],"left_elbow":[45,145],"left_wrist":[75,145],"right_shoulder":[-15,145],"right_elbow":[-45,145],"right_wrist":[-75,145],"left_hip":[10,95],"left_knee":[11,52],"left_ankle":[12,8],"right_hip":[-10,95],"right_knee":[-11,52],"right_ankle":[-12,8]}' \
      '{"right_shoulder":[-15,145],"right_elbow":[-25,175],"right_wrist":[-30,205],"left_shoulder":[15,145],"left_elbow":[18,115],"left_wrist":[20,85]}' \
      '{"pelvis":[0,100],"left_hip":[10,95],"left_knee":[30,60],"left_ankle":[40,10],"right_hip":[-10,95],"right_knee":[-30,60],"right_ankle":[-40,10]}'; do
    for options in '{"limit": 100000}' '{"limit": 100000, "rank": "paper"}'; do
      $run "SELECT * FROM sketch_search('$sketch', '$options') ORDER BY rank"
    done
  done >>"$out"
}
same_answers() {
  local round=$1
  searches ingest_sql "$WORK/ingest-$round.txt"
  searches search_sql "$WORK/search-$round.txt"
  [[ $(wc -l <"$WORK/ingest-$round.txt") -gt 100 ]] || fail "round $round: only $(wc -l <"$WORK/ingest-$round.txt") result rows"
  diff -u "$WORK/ingest-$round.txt" "$WORK/search-$round.txt" >&2 \
    || fail "round $round: the search node's answers differ from the ingest node's (above)"
  diff -u <(sqlite3 "$INGEST" .dump) <(sqlite3 -readonly "$SEARCH" .dump) >/dev/null \
    || fail "round $round: the search node's tables differ from the ingest node's"
  say "round $round: $(clip_count "$SEARCH") clips; $(wc -l <"$WORK/search-$round.txt") result rows the same on both nodes, and every table"
}

# The ingest node: Litestream replicates a database that exists, in WAL mode.
sqlite3 "$INGEST" "PRAGMA journal_mode = WAL" >/dev/null
"$LITESTREAM" replicate -config "$WORK/litestream.yml" >"$WORK/litestream.log" 2>&1 &
litestream_pid=$!
wait_for "Litestream's first snapshot" replica_started

"$BUILD/posesketch-load" --quiet "$INGEST" "${clips[@]:0:4}"
follow
same_answers 1

"$BUILD/posesketch-load" --quiet "$INGEST" "${clips[@]:4}"
follow
same_answers 2
[[ $(clip_count "$SEARCH") == ${#clips[@]} ]] || fail "the search node has $(clip_count "$SEARCH") clips, not ${#clips[@]}"
