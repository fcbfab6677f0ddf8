#!/usr/bin/env bash
# Retrieval-quality benchmark, one command (docs/quality-bench.md explains it):
# builds posesketch-load and posesketch-bench-quality, builds a database of the
# whole shared corpus in /tmp if there is none (default index settings), draws
# the queries, runs them through sketch_search with both rankings and through
# the nearest-neighbour scan, prints the tables and writes them into
# docs/quality-bench.md. Same tables on every run.
#
# Settings (environment): BUILD_DIR (build), QUALITY_DB
# (/tmp/posesketch-quality/corpus.db; delete it to rebuild; one of another
# schema version is rebuilt), QUERIES (400 per
# level), SEED (20240601), TOLERANCES (10,15,20,30: tolerance_deg values also
# tried; empty for none), SWEEP_QUERIES (200: queries per level they are tried
# on), VERIFY_RECALL (10: queries per level whose key recall is checked against
# an unlimited search), JOBS (2: query threads), POSESKETCH_SHARED_DIR (../shared).
set -euo pipefail
cd "$(dirname "$0")/../.."

BUILD_DIR=${BUILD_DIR:-build}
DB=${QUALITY_DB:-/tmp/posesketch-quality/corpus.db}
QUERIES=${QUERIES:-400}
SEED=${SEED:-20240601}
TOLERANCES=${TOLERANCES-10,15,20,30}
SWEEP_QUERIES=${SWEEP_QUERIES:-200}
VERIFY_RECALL=${VERIFY_RECALL:-10}
JOBS=${JOBS:-2}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh

say() { printf '%s\n' "$*" >&2; }
die() { say "bench/quality/run.sh: $*"; exit 1; }
[[ -d $CORPUS ]] || die "corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)"

BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-load posesketch-bench-quality >/dev/null

# A database of another schema version (an older build's) is built again.
SCHEMA_VERSION=$(sed -n "s/^INSERT INTO posesketch_meta VALUES ('schema_version', \([0-9]*\));/\1/p" sql/schema.sql)
[[ -n $SCHEMA_VERSION ]] || die "no schema_version in sql/schema.sql"
if [[ -s $DB ]]; then
    version=$(/usr/bin/python3 - "$DB" <<'PY' || true
import sqlite3, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
print(db.execute("SELECT value FROM posesketch_meta WHERE key = 'schema_version'").fetchone()[0])
PY
)
    [[ $version == "$SCHEMA_VERSION" ]] || { say "rebuilding $DB: schema version ${version:-unknown}, not $SCHEMA_VERSION"; rm -f "$DB"; }
fi
if [[ ! -s $DB ]]; then
    say "building $DB from $CORPUS"
    mkdir -p "$(dirname "$DB")"
    partial=$DB.partial.$$
    rm -f "$partial" "$partial-wal" "$partial-shm"
    "$BUILD_DIR/posesketch-load" --quiet --jobs 2 "$partial" "$CORPUS" ||
        die "posesketch-load failed"
    # WAL pages are folded in before the rename, so the file stands alone.
    /usr/bin/python3 - "$partial" <<'PY'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.execute("PRAGMA journal_mode = DELETE")
db.close()
PY
    mv "$partial" "$DB"
fi

args=(--corpus "$CORPUS" --db "$DB" --queries "$QUERIES" --seed "$SEED"
      --verify-recall "$VERIFY_RECALL" --sweep-queries "$SWEEP_QUERIES" --jobs "$JOBS"
      --doc docs/quality-bench.md)
[[ -n $TOLERANCES ]] && args+=(--tolerances "$TOLERANCES")
"$BUILD_DIR/posesketch-bench-quality" "${args[@]}"
