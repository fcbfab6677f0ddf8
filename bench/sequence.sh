#!/usr/bin/env bash
# Sequence search benchmark, one command (docs/sequence-bench.md shows a run):
#
#   bench/sequence.sh            databases of about 82k, 1M and 10M frames
#   bench/sequence.sh --no-10m   the first two only
#
# The databases are the search benchmark's (bench/search/build_databases.sh,
# kept in BENCH_TMP and shared with bench/search.sh); the sequences are runs
# of 2 and 3 consecutive drawings of its 55 (bench/search/bench_sketches.h).
# Per database and length: sketch_sequence p50 / p95 against the hand-written
# SQL in the same run (bench/search/time_sequences.py says what it is).
# Settings (environment): BUILD_DIR (build), BENCH_TMP
# (/tmp/posesketch-bench-search), REPEAT (3), LOADER_COPIES (12; 1 builds the
# larger databases by duplicating the first copy in SQL, much faster),
# POSESKETCH_SHARED_DIR (../shared).
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-search}
REPEAT=${REPEAT:-3}
LOADER_COPIES=${LOADER_COPIES:-12}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh
COPIES=(1 12 120)
[[ ${1:-} == --no-10m ]] && COPIES=(1 12)
[[ $# -gt 0 && ${1:-} != --no-10m ]] && { echo "usage: bench/sequence.sh [--no-10m]" >&2; exit 2; }

say() { printf '%s\n' "$*" >&2; }
[[ -d $CORPUS ]] || { say "bench/sequence.sh: corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)"; exit 1; }
scripts/setup-deps.sh >/dev/null
command -v sqlite3 >/dev/null || { say "bench/sequence.sh: needs the sqlite3 shell (apt-get install sqlite3)"; exit 1; }
mkdir -p "$TMP"

say "bench: building posesketch-load, posesketch and posesketch-bench-search in $BUILD_DIR"
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-load posesketch posesketch-bench-search \
  >"$TMP/build.log" 2>&1 || { tail -n 30 "$TMP/build.log" >&2; say "bench/sequence.sh: build failed"; exit 1; }
bench/search/build_databases.sh "$BUILD_DIR/posesketch-load" "$CORPUS" "$TMP" "$LOADER_COPIES" "${COPIES[@]}" \
  >"$TMP/databases.txt" || { say "bench/sequence.sh: building the databases failed"; exit 1; }
mapfile -t DATABASES <"$TMP/databases.txt"

sketches=$TMP/sketches.jsonl
"$BUILD_DIR/posesketch-bench-search" "${DATABASES[0]}" --dump-sketches "$sketches"
echo "| corpus copies | frames | drawings | sequences | sketch_sequence p50 / p95 ms | hand-written SQL, limit 1000, p50 / p95 | SQL / ours (p50) | hand-written SQL, limit 100000, p50 / p95 (sequences timed) | SQL / ours (p50) | sequences found (median) |"
echo "|---|---:|---:|---:|---|---|---:|---|---:|---:|"
for i in "${!COPIES[@]}"; do
  say "bench: timing ${DATABASES[$i]##*/}"
  # The hand-written SQL over every result takes about 4 s a 3-drawing
  # sequence at 82k frames and a minute at 1M: a few sequences, none at 10M.
  every=6
  ((COPIES[i] >= 12)) && every=18
  ((COPIES[i] >= 100)) && every=0
  /usr/bin/python3 bench/search/time_sequences.py "$BUILD_DIR/posesketch.so" "${DATABASES[$i]}" "$sketches" \
    "${COPIES[$i]}×" "$REPEAT" "$every"
done
