#!/usr/bin/env bash
# Deep-chain benchmark (issue: a 9 MB file with a 300,000-deep chain took 127 s
# to map). One command, two tables:
#  - in memory, posesketch-bench-deep-chain: reading the hierarchy, mapping the
#    rig and the whole ingest path for chains of 10k to 300k joints, beside the
#    old per-joint walk to the root (the baseline, in the same run, where it
#    finishes in seconds);
#  - end to end, posesketch-load into a fresh database: the 300k-joint file
#    with limits raised to take it, the same file with the default limits
#    (refused at the joint past them), and as the baseline an ordinary clip of
#    the same size (cmu-mb/02_01 repeated, from the shared corpus).
# Fails (exit 1) when the 300k-joint import takes longer than BOUND_S seconds.
#
# Settings (environment): BUILD_DIR (build), SIZES ("10000 30000 100000 300000"),
# REPEAT (5), BOUND_S (10), BENCH_TMP (/tmp/posesketch-bench-deep-chain),
# POSESKETCH_SHARED_DIR (../shared).
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
SIZES=${SIZES:-"10000 30000 100000 300000"}
REPEAT=${REPEAT:-5}
BOUND_S=${BOUND_S:-10}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-deep-chain}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
PLAIN_SOURCE=$SHARED/data/bvh/cmu-mb/02_01.bvh
LOADER=$BUILD_DIR/posesketch-load
BENCH=$BUILD_DIR/posesketch-bench-deep-chain
DEEP=300000

say() { printf '%s\n' "$*" >&2; }
die() { say "bench/deep_chain.sh: $*"; exit 1; }
mkdir -p "$TMP"

scripts/setup-deps.sh
say "bench: building posesketch-load and posesketch-bench-deep-chain in $BUILD_DIR"
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-load posesketch-bench-deep-chain \
  >"$TMP/build.log" 2>&1 || { tail -n 30 "$TMP/build.log" >&2; die "build failed"; }

echo "## In memory (median of $REPEAT runs, ms)"
echo
# shellcheck disable=SC2086
"$BENCH" --repeat "$REPEAT" $SIZES
echo

# Seconds a command takes, its exit status kept apart: "seconds status".
timed() {
  local start end status=0
  start=$(date +%s.%N)
  "$@" >"$TMP/out.txt" 2>"$TMP/err.txt" || status=$?
  end=$(date +%s.%N)
  printf '%s %s\n' "$(calc "$end - $start")" "$status"
}
# Arithmetic with awk, which every Debian has (bc is not always there).
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }
mb() { calc "$(stat -c %s "$1") / 1000000"; }
fresh_db() { rm -f "$TMP/db.db" "$TMP/db.db-wal" "$TMP/db.db-shm"; echo "$TMP/db.db"; }

"$BENCH" --write "$DEEP" "$TMP/deep.bvh"
deep_bytes=$(stat -c %s "$TMP/deep.bvh")
echo "## End to end, posesketch-load into a fresh database (s)"
echo
echo "| file | MB | limits | s | exit | result |"
echo "|---|---:|---|---:|---:|---|"
read -r raised_s raised_status < <(timed "$LOADER" --max-joints 400000 --max-depth 400000 "$(fresh_db)" "$TMP/deep.bvh")
raised_result=$(tail -n 1 "$TMP/out.txt")
echo "| $DEEP-joint chain | $(printf '%.1f' "$(mb "$TMP/deep.bvh")") | --max-joints/--max-depth 400000 | $(printf '%.2f' "$raised_s") | $raised_status | ${raised_result%% (*} |"
read -r default_s default_status < <(timed "$LOADER" "$(fresh_db)" "$TMP/deep.bvh")
default_result=$(head -c 160 "$TMP/err.txt" | head -n 1)
echo "| $DEEP-joint chain | $(printf '%.1f' "$(mb "$TMP/deep.bvh")") | default (10000 joints, depth 1000) | $(printf '%.3f' "$default_s") | $default_status | \`${default_result#"$TMP/"}...\` |"
if [[ -f $PLAIN_SOURCE ]]; then
  python3 bench/ingest_make_large.py "$PLAIN_SOURCE" "$TMP/plain.bvh" "$deep_bytes" >/dev/null
  read -r plain_s plain_status < <(timed "$LOADER" "$(fresh_db)" "$TMP/plain.bvh")
  plain_result=$(tail -n 1 "$TMP/out.txt")
  echo "| baseline: cmu-mb/02_01 repeated (31 joints) | $(printf '%.1f' "$(mb "$TMP/plain.bvh")") | default | $(printf '%.2f' "$plain_s") | $plain_status | ${plain_result%% (*} |"
  echo
  echo "The $DEEP-joint chain against a clip of the same size: $(printf '%.2f' "$(calc "$raised_s / $plain_s")")x its time."
else
  say "bench: $PLAIN_SOURCE not found (set POSESKETCH_SHARED_DIR): no baseline row"
fi
echo
[[ $raised_status == 0 ]] || die "the deep chain did not import (exit $raised_status): $(cat "$TMP/err.txt")"
[[ $default_status == 1 ]] || die "the default limits did not refuse the deep chain (exit $default_status)"
if awk "BEGIN { exit !($raised_s > $BOUND_S) }"; then
  die "the $DEEP-joint chain took $raised_s s, over the bound of $BOUND_S s"
fi
echo "Bound: the $DEEP-joint chain imports in $(printf '%.2f' "$raised_s") s, within $BOUND_S s."
rm -f "$TMP/deep.bvh" "$TMP/plain.bvh" "$TMP"/db.db*
