#!/usr/bin/env bash
# ctest's browser test of the sketch page (sketch_page_test.mjs): makes the
# demo database, installs npm's playwright-core (no browser: it drives
# Debian's chromium) into the build tree when it is missing, and runs the
# test against posesketch-serve. Screenshots and timings stay in
# BUILD/test-artifacts/sketch-page/.
#
#   tests/browser/run_sketch_page_test.sh BUILD_DIR            the whole test, on the demo clips
#   tests/browser/run_sketch_page_test.sh BUILD_DIR DB ARTIFACTS
#                       drags only, on the database DB, and reports the
#                       drag-to-results times (bench/page_latency.sh)
#   tests/browser/run_sketch_page_test.sh BUILD_DIR DB --screenshot FILE
#                       the README's picture of the page on DB
#
# Exits 77 (ctest: skipped), saying why, without node, chromium, or an npm
# registry to install playwright-core from; scripts/test.sh (through setup-deps.sh)
# installs node and chromium where they are missing.
set -euo pipefail
BUILD=$(cd "$1" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
PLAYWRIGHT_VERSION=1.66.0
PLAYWRIGHT_DIR=$BUILD/node/playwright-core-$PLAYWRIGHT_VERSION
ARTIFACTS=$BUILD/test-artifacts/sketch-page
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}

skip() { echo "skipped: $*"; exit 77; }
command -v node >/dev/null || skip "node is not installed"
[[ -x $CHROMIUM ]] || skip "no chromium at $CHROMIUM (apt-get install chromium)"
if [[ ! -f $PLAYWRIGHT_DIR/node_modules/playwright-core/package.json ]]; then
  mkdir -p "$PLAYWRIGHT_DIR"
  npm install --prefix "$PLAYWRIGHT_DIR" --no-audit --no-fund --silent "playwright-core@$PLAYWRIGHT_VERSION" >/dev/null 2>&1 \
    || skip "npm could not install playwright-core@$PLAYWRIGHT_VERSION into $PLAYWRIGHT_DIR (no registry?)"
fi

if [[ $# -ge 4 && $3 == --screenshot ]]; then
  CHROMIUM=$CHROMIUM exec node "$HERE/sketch_page_test.mjs" --playwright "$PLAYWRIGHT_DIR" \
    --serve "$BUILD/posesketch-serve" --db "$2" --screenshot "$4"
fi
if [[ $# -ge 3 ]]; then
  mkdir -p "$3"
  CHROMIUM=$CHROMIUM exec node "$HERE/sketch_page_test.mjs" --playwright "$PLAYWRIGHT_DIR" \
    --serve "$BUILD/posesketch-serve" --db "$2" --artifacts "$3" --latency-only
fi

rm -rf "$ARTIFACTS"
mkdir -p "$ARTIFACTS"
"$BUILD/posesketch-demo-clips" "$ARTIFACTS/clips" >/dev/null
"$BUILD/posesketch-load" --quiet "$ARTIFACTS/demo.db" "$ARTIFACTS/clips"
CHROMIUM=$CHROMIUM exec node "$HERE/sketch_page_test.mjs" --playwright "$PLAYWRIGHT_DIR" \
  --serve "$BUILD/posesketch-serve" --load "$BUILD/posesketch-load" --db "$ARTIFACTS/demo.db" \
  --artifacts "$ARTIFACTS" --expect-top t_pose
