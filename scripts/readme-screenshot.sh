#!/usr/bin/env bash
# The README's picture of the sketch page (docs/sketch-page.png): the page in
# headless chromium on the shared corpus, arms up, the first result playing.
#
#   scripts/readme-screenshot.sh [DB]     (default: the corpus imported into out/corpus.db)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
DB=${1:-out/corpus.db}
scripts/setup-deps.sh chromium $(command -v node >/dev/null || echo nodejs) $(command -v npm >/dev/null || echo npm)
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-serve posesketch-load >/dev/null
if [[ ! -f $DB ]]; then
  mkdir -p "$(dirname "$DB")"
  "$BUILD_DIR/posesketch-load" --jobs 2 --quiet "$DB" "$SHARED/data/bvh"
fi
tests/browser/run_sketch_page_test.sh "$BUILD_DIR" "$DB" --screenshot "$PWD/docs/sketch-page.png"
