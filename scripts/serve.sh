#!/usr/bin/env bash
# The sketch page in one command: builds posesketch-serve (and what the demo
# needs), makes the demo database as scripts/demo.sh does when no database
# is given and out/demo/demo.db is not there yet, and serves it.
#
#   scripts/serve.sh                      the demo clips, at http://127.0.0.1:8080/
#   scripts/serve.sh library.db --port 9000
#
# Arguments after the database go to posesketch-serve (--host, --port,
# --threads, --quiet). BUILD_DIR (build) and DEMO_DIR (out/demo) as for demo.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
DEMO_DIR=${DEMO_DIR:-out/demo}
mkdir -p "$DEMO_DIR"
echo "serve: building (log: $DEMO_DIR/serve-build.log) ..."
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-serve posesketch-load posesketch-demo-clips \
  >"$DEMO_DIR/serve-build.log" 2>&1 || { tail -n 40 "$DEMO_DIR/serve-build.log"; echo "serve: build failed" >&2; exit 1; }
if [[ $# -gt 0 && $1 != -* ]]; then
  DB=$1
  shift
else
  DB=$DEMO_DIR/demo.db
  if [[ ! -f $DB ]]; then
    echo "serve: making the demo database $DB"
    rm -rf "$DEMO_DIR/clips"
    "$BUILD_DIR/posesketch-demo-clips" "$DEMO_DIR/clips" >/dev/null
    "$BUILD_DIR/posesketch-load" --quiet "$DB" "$DEMO_DIR/clips"
  fi
fi
exec "$BUILD_DIR/posesketch-serve" "$DB" "$@"
