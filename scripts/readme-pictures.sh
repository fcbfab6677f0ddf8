#!/usr/bin/env bash
# Makes the README's pictures (docs/pictures/*.svg) with the picture
# functions on the demo clips: builds, writes the demo clips, imports them
# into a fresh database in $DEMO_DIR, and runs sql/examples/pictures.sql.
# Run it after changing how pictures are drawn; a test checks that the
# committed files are what the functions make.
#   BUILD_DIR (default build)   DEMO_DIR (default out/readme-pictures)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
DEMO_DIR=${DEMO_DIR:-out/readme-pictures}
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch posesketch-load posesketch-demo-clips >/dev/null
rm -rf "$DEMO_DIR"
"$BUILD_DIR/posesketch-demo-clips" "$DEMO_DIR/clips" >/dev/null
"$BUILD_DIR/posesketch-load" --quiet "$DEMO_DIR/demo.db" "$DEMO_DIR/clips"
mkdir -p docs/pictures
sqlite3 -bail "$DEMO_DIR/demo.db" -cmd ".load $BUILD_DIR/posesketch" <sql/examples/pictures.sql >/dev/null
ls -l docs/pictures/*.svg
