#!/usr/bin/env bash
# Search benchmark, one command (docs/search-bench.md shows and explains a run):
#
#   bench/search.sh            databases of about 100k, 1M and 10M frames
#   bench/search.sh --no-10m   the first two only
#
#  - databases: the shared corpus (82,286 frames) imported 1, 12 and 120 times
#    under new names (bench/search/build_databases.sh: the first copies by
#    posesketch-load --jobs 2, later ones duplicated in SQL), kept in BENCH_TMP
#    and reused by later runs;
#  - a fixed set of 55 drawings (bench/search/bench_sketches.h);
#  - per database: sketch_search latency p50/p95/p99 (warm; the cold first
#    search apart) with the default options (the shape ranking, 20°) and with
#    {"rank": "paper"} (10°; the plain columns, and SELECT *, scores read);
#    for each tolerance the plain-SQL scan of frame_keys that answers the
#    same full-match question, its p50 and its ratio to the search, and the
#    number of full matches, checked against the scan's;
#  - latency by answer size: drawings grouped by their number of full matches;
#  - the memory of 8 connections in one process against one's, and whether
#    they all answer alike (they share one index in memory);
#  - cold start: COLD_STARTS (7) times, a new connection's first search with
#    no other connection holding the index (the index loaded from the
#    database's index images), its CPU time and minor page faults, beside
#    reading the segment rows, building the index from them and the
#    full-body combination index alone.
#
# Settings (environment): BUILD_DIR (build), BENCH_TMP (/tmp/posesketch-bench-search),
# PRAGMAS (settings for the timed connection, ';'-separated, e.g.
# "mmap_size = 4000000000"; default none: SQLite's 2 MB page cache),
# REPEAT (5: timed passes over the drawings), CONNECTIONS (8: connections whose
# memory is measured against one's; they share one index), COLD_STARTS (7: fresh
# connections timed), LOADER_COPIES (12: copies parsed
# by the loader; LOADER_COPIES=120 builds the 10M database with the loader
# alone, which takes one to two hours on two shared cores), COMPARE_EXTENSION
# (a posesketch.so of another commit: its p50/p95/p99 beside this one's, through
# Debian's python3), POSESKETCH_SHARED_DIR (../shared).
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-search}
REPEAT=${REPEAT:-5}
CONNECTIONS=${CONNECTIONS:-8}
COLD_STARTS=${COLD_STARTS:-7}
LOADER_COPIES=${LOADER_COPIES:-12}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh
COPIES=(1 12 120)
[[ ${1:-} == --no-10m ]] && COPIES=(1 12)
[[ $# -gt 0 && ${1:-} != --no-10m ]] && { echo "usage: bench/search.sh [--no-10m]" >&2; exit 2; }

say() { printf '%s\n' "$*" >&2; }
[[ -d $CORPUS ]] || { say "bench/search.sh: corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)"; exit 1; }
command -v sqlite3 >/dev/null || { say "bench/search.sh: needs the sqlite3 shell (apt-get install sqlite3)"; exit 1; }
mkdir -p "$TMP"

say "bench: building posesketch-load, posesketch and posesketch-bench-search in $BUILD_DIR"
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-load posesketch posesketch-bench-search \
  >"$TMP/build.log" 2>&1 || { tail -n 30 "$TMP/build.log" >&2; say "bench/search.sh: build failed"; exit 1; }

start=$(date +%s)
# Through a file, so that a failure stops the bench (a process substitution would hide it).
bench/search/build_databases.sh "$BUILD_DIR/posesketch-load" "$CORPUS" "$TMP" "$LOADER_COPIES" "${COPIES[@]}" \
  >"$TMP/databases.txt" || { say "bench/search.sh: building the databases failed"; exit 1; }
mapfile -t DATABASES <"$TMP/databases.txt"
say "bench: databases ready ($(($(date +%s) - start)) s)"

pragmas=()
IFS=';' read -ra settings <<<"${PRAGMAS:-}"
for p in "${settings[@]}"; do [[ -n ${p// /} ]] && pragmas+=(--pragma "$p"); done

results=$TMP/results.txt
: >"$results"
for i in "${!COPIES[@]}"; do
  copies=${COPIES[$i]} db=${DATABASES[$i]}
  # The scans take seconds a drawing at 10M frames: every fifth drawing there.
  every=1
  ((copies >= 100)) && every=5
  say "bench: timing ${db##*/}"
  "$BUILD_DIR/posesketch-bench-search" "$db" --repeat "$REPEAT" --brute-every "$every" "${pragmas[@]}" \
    --label "${copies}×" --per-sketch >>"$results"
  say "bench: $CONNECTIONS connections of one process on ${db##*/}"
  "$BUILD_DIR/posesketch-bench-search" "$db" --connections "$CONNECTIONS" "${pragmas[@]}" --label "${copies}×" >>"$results"
  say "bench: $COLD_STARTS fresh connections' first searches on ${db##*/}"
  "$BUILD_DIR/posesketch-bench-search" "$db" --cold-start "$COLD_STARTS" --repeat 2 "${pragmas[@]}" \
    --label "${copies}×" >>"$results"
done

frames_header='| corpus copies | frames | clips | segments | index MB | load ms | cold ms'
echo
echo "### Latency (ms) and the scans"
echo
echo "$frames_header | shape (default) p50 / p95 / p99 | its scan p50 | scan / shape | its full matches median / max | paper p50 / p95 / p99 | paper SELECT * p50 / p95 / p99 | paper core p50 | its scan p50 | scan / paper | its full matches median / max | answers checked |"
echo "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---|---|---|---:|---:|---:|---|---|"
grep '^SUMMARY|' "$results" | sed 's/^SUMMARY|/|/'
echo
echo "### Memory of $CONNECTIONS connections in one process (resident MB added by searching every drawing at both rankings)"
echo
echo "| corpus copies | connections | one connection | all of them | all / one | index loads | answers |"
echo "|---|---:|---:|---:|---:|---:|---|"
grep '^CONNECTIONS|' "$results" | sed 's/^CONNECTIONS|/|/'
echo
echo "### Cold start: a new connection's first search, no other connection holding the index (ms; $COLD_STARTS connections)"
echo
echo "| corpus copies | frames | segments | segment rows read | index built from them | full-body combination index | first search median / min / max | its CPU time | its page faults | then the paper ranking | warm shape p50 | warm paper p50 | index loads |"
echo "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---|"
grep '^COLD|' "$results" | sed 's/^COLD|/|/'
echo
echo "### Search p50 (ms) by number of full matches"
echo
echo "| corpus copies | ranking | full matches | drawings | median of p50 | largest p50 | partial results enumerated (median) |"
echo "|---|---|---|---:|---:|---:|---:|"
grep '^BUCKET|' "$results" | sed 's/^BUCKET|/|/'
echo
echo "### Per drawing (ms)"
echo
echo "| corpus copies | drawing | shape: full matches | scored | shape | its scan | paper: full matches | partial results | core | paper | SELECT * | its scan |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
grep '^SKETCH|' "$results" | sed 's/^SKETCH|/|/'

if [[ -n ${COMPARE_EXTENSION:-} ]]; then
  sketches=$TMP/sketches.jsonl
  "$BUILD_DIR/posesketch-bench-search" "${DATABASES[0]}" --dump-sketches "$sketches"
  echo
  echo "### Against $COMPARE_EXTENSION (python3, plain columns, p50 / p95 / p99 ms)"
  echo
  echo "| corpus copies | that extension | this one |"
  echo "|---|---|---|"
  for i in "${!COPIES[@]}"; do
    db=${DATABASES[$i]}
    ((${COPIES[$i]} >= 100)) && passes=1 || passes=2
    that=$(/usr/bin/python3 bench/search/time_extension.py "$COMPARE_EXTENSION" "$db" "$sketches" "$passes")
    this=$(/usr/bin/python3 bench/search/time_extension.py "$BUILD_DIR/posesketch.so" "$db" "$sketches" "$passes")
    echo "| ${COPIES[$i]}× | $that | $this |"
  done
fi
