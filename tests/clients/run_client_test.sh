#!/usr/bin/env bash
# One SQLite client loading posesketch.so as its users do (ctest's
# clients.CLIENT): it imports the demo's wave.bvh with bvh_import, records
# the take in a table of its own (takes: clip_id, project), runs the search
# of search.sql, joined with clips and takes, and a sketch with an unknown
# joint, which must come back as an SQL error. What it prints must be
# expected_rows.txt, line for line; its first line, the SQLite it runs, is
# reported and not compared (each client brings its own).
#
#   tests/clients/run_client_test.sh CLIENT BUILD_DIR
#   CLIENT: sqlite3_shell, python_sqlite3, apsw, sqlite_utils, better_sqlite3, libsql
# The fixture "tools" (tests/tools/setup.sh) installs the clients.
set -euo pipefail
CLIENT=$1
HERE=$(cd "$(dirname "$0")" && pwd)
BUILD=$(cd "$2" && pwd)
EXTENSION=$BUILD/posesketch.so
NODE_MODULES=$BUILD/node/tools/node_modules
WORK=$(mktemp -d "${TMPDIR:-/tmp}/posesketch-client-$CLIENT-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
"$BUILD/posesketch-demo-clips" "$WORK/clips" >/dev/null
CLIP=$WORK/clips/wave.bvh
DB=$WORK/library.db
SEARCH=$HERE/search.sql
BAD_SKETCH='{"wing": [0, 1]}'
from_message() { sed -n 's/.*\(sketch_search:\)/error: \1/p'; }

case $CLIENT in
  sqlite3_shell)
    sqlite3 -bail "$DB" <<SQL
.load $BUILD/posesketch
SELECT 'sqlite ' || sqlite_version();
SELECT 'imported ' || bvh_import('$CLIP');
CREATE TABLE takes(clip_id INTEGER PRIMARY KEY, project TEXT);
INSERT INTO takes SELECT clip_id, 'greetings' FROM clips WHERE name = 'wave';
.read $SEARCH
SQL
    ! sqlite3 "$DB" -cmd ".load $BUILD/posesketch" "SELECT * FROM sketch_search('$BAD_SKETCH')" 2>&1 | from_message
    ;;
  python_sqlite3 | apsw)
    # Debian's python3: its sqlite3 module can load extensions (see the README).
    /usr/bin/python3 "$HERE/python_client.py" "${CLIENT#python_}" "$EXTENSION" "$DB" "$CLIP" "$SEARCH"
    ;;
  sqlite_utils)
    # query SQL [OPTION...]: after --, an SQL text that starts with a comment
    # is not taken for an option; the TSV's CRLF line ends made LF.
    query() {
      sqlite-utils query --load-extension "$EXTENSION" --tsv --no-headers "${@:2}" -- "$DB" "$1" | tr -d '\r'
    }
    echo "sqlite $(query "SELECT sqlite_version()")"
    clip_id=$(query "SELECT bvh_import(:clip)" -p clip "$CLIP")
    echo "imported $clip_id"
    echo "{\"clip_id\": $clip_id, \"project\": \"greetings\"}" | sqlite-utils insert "$DB" takes - --pk clip_id
    query "$(cat "$SEARCH")" | tr '\t' '|'
    ! query "SELECT * FROM sketch_search(:sketch)" -p sketch "$BAD_SKETCH" 2>&1 | from_message
    ;;
  better_sqlite3 | libsql)
    node "$HERE/node_client.cjs" "$NODE_MODULES" "${CLIENT/_/-}" "$EXTENSION" "$DB" "$CLIP" "$SEARCH"
    ;;
  *)
    echo "run_client_test.sh: unknown client '$CLIENT'" >&2
    exit 2
    ;;
esac >"$WORK/output.txt"

echo "clients.$CLIENT: $(head -n 1 "$WORK/output.txt")"
if ! diff -u "$HERE/expected_rows.txt" <(tail -n +2 "$WORK/output.txt"); then
  echo "clients.$CLIENT: the rows above differ from tests/clients/expected_rows.txt" >&2
  exit 1
fi
echo "clients.$CLIENT: $(($(wc -l <"$HERE/expected_rows.txt"))) lines as expected"
