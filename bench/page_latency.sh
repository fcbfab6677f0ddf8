#!/usr/bin/env bash
# The sketch page's drag-to-results time on the 1M-frame database, in a real
# browser, one command:
#
#   bench/page_latency.sh
#
# Builds the search benchmark's database of the shared corpus imported 12
# times (987,432 frames; bench/search/build_databases.sh, kept in BENCH_TMP
# and reused), then runs the page's browser test (tests/browser/, headless
# Debian chromium driven by playwright-core) in its drag-only mode: four
# joints dragged in 12 steps each, a frame apart, as a hand drags them. For
# every result list drawn it reports the time from the earliest input not
# yet answered to the frame that shows its results, and where that time went
# (waiting to be sent, the request, the server's own part of it, drawing).
# Settings: BUILD_DIR (build), BENCH_TMP (/tmp/posesketch-bench-search),
# POSESKETCH_SHARED_DIR (../shared). On two shared cores, beside the browser.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-search}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh
[[ -d $CORPUS ]] || { echo "bench/page_latency.sh: corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)" >&2; exit 1; }
mkdir -p "$TMP"
scripts/setup-deps.sh chromium $(command -v node >/dev/null || echo nodejs) $(command -v npm >/dev/null || echo npm)
echo "bench: building posesketch-serve and posesketch-load in $BUILD_DIR" >&2
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-serve posesketch-load >"$TMP/page-build.log" 2>&1 \
  || { tail -n 30 "$TMP/page-build.log" >&2; echo "bench/page_latency.sh: build failed" >&2; exit 1; }
DB=$(bench/search/build_databases.sh "$BUILD_DIR/posesketch-load" "$CORPUS" "$TMP" 12 12)
frames=$(sqlite3 "$DB" "SELECT sum(frame_count) FROM clips")
echo "### The sketch page on $frames frames: drag to results in headless chromium"
echo
tests/browser/run_sketch_page_test.sh "$BUILD_DIR" "$DB" "$TMP/page-latency"
