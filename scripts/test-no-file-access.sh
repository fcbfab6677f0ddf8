#!/usr/bin/env bash
# Builds the server flavour (-DPOSESKETCH_NO_FILE_ACCESS=ON: the extension
# only, no file access) and checks it in the stock sqlite3 shell: a path is
# refused, BVH text given as a BLOB imports, and a search finds it.
#   BUILD_DIR (default build-no-file-access)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-deps.sh
BUILD_DIR=${BUILD_DIR:-build-no-file-access}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DPOSESKETCH_NO_FILE_ACCESS=ON >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target posesketch posesketch-demo-clips

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$BUILD_DIR/posesketch-demo-clips" "$work/clips" >/dev/null
sql() { sqlite3 -bail "$work/server.db" -cmd ".load $BUILD_DIR/posesketch" "$@" 2>&1; }

fail() { echo "no-file-access build: $*" >&2; exit 1; }
out=$(sql "SELECT bvh_import('$work/clips/t_pose.bvh')" || true)
[[ $out == *"this build of posesketch has no file access"* ]] || fail "a path was not refused: $out"
out=$(sql "SELECT bvh_import(readfile('$work/clips/t_pose.bvh'), '{\"name\": \"t_pose\"}')")
[[ $out == 1 ]] || fail "the BLOB did not import: $out"
out=$(sql "SELECT c.name FROM sketch_search('{\"neck\": [0, 1.5], \"left_shoulder\": [0.2, 1.5], \"left_elbow\": [0.5, 1.5],
             \"left_wrist\": [0.8, 1.5], \"right_shoulder\": [-0.2, 1.5], \"right_elbow\": [-0.5, 1.5],
             \"right_wrist\": [-0.8, 1.5]}', '{\"limit\": 1}') AS s JOIN clips AS c USING (clip_id)")
[[ $out == t_pose ]] || fail "the search did not find the clip: $out"
echo "no-file-access build: a path is refused, a BLOB imports, the search finds it"
