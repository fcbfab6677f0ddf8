#!/usr/bin/env bash
# Export and pictures benchmark, one command (docs/pictures-bench.md shows and
# explains a run): the shared corpus imported into a fresh database and
# exported again with bvh_export, frames/s of each in the same run; and
# pose_svg, pose_sketch and the other picture functions per call on random
# frames, beside a plain read of the same frames' rows.
#
# Settings (environment): BUILD_DIR (build), BENCH_TMP (/tmp/posesketch-bench-pictures),
# REPEAT (3), CALLS (2000), POSESKETCH_SHARED_DIR (../shared).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-pictures}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh
[[ -d $CORPUS ]] || { echo "bench/pictures.sh: corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)" >&2; exit 1; }
mkdir -p "$TMP"
echo "bench: building posesketch-bench-pictures in $BUILD_DIR" >&2
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-bench-pictures >"$TMP/build.log" 2>&1 ||
  { tail -n 30 "$TMP/build.log" >&2; echo "bench/pictures.sh: build failed" >&2; exit 1; }
echo "posesketch export and pictures benchmark  $(date -u '+%Y-%m-%d %H:%M UTC')  commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
echo
"$BUILD_DIR/posesketch-bench-pictures" "$CORPUS" "$TMP" --repeat "${REPEAT:-3}" --calls "${CALLS:-2000}"
echo
echo "load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
