#!/usr/bin/env bash
# Ingest benchmark, one command, one table (docs/ingest-bench.md explains it):
#  - end to end: posesketch-load into a fresh database in /tmp (read, kinematics,
#    index, write), frames/s and MB/s, for the shared corpus with --jobs 1 and 2
#    and for two files made here by repeating a 31-joint CMU clip, 60 MB and
#    200 MB (LARGE_MB);
#  - peak memory (max RSS) for both files;
#  - the baseline: three.js's BVHLoader.parse on the same files under node;
#  - where the time goes: the pipeline's stages in memory (parse, kinematics,
#    index), and the writes statement by statement (bench/ingest_writes.cpp);
#  - database bytes per frame against the BVH text.
#
# Settings (environment): BUILD_DIR (build), REPEAT (3: runs per end-to-end case,
# median reported), THREE_REPEAT (3: three.js corpus runs), THREE_LARGE_REPEAT
# (1: three.js large-file runs; each takes minutes), LARGE_MB (200), MID_MB (60),
# BENCH_TMP (/tmp/posesketch-bench-ingest), THREE_DIR (/tmp/posesketch-bench-node),
# POSESKETCH_SHARED_DIR (../shared).
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
REPEAT=${REPEAT:-3}
THREE_REPEAT=${THREE_REPEAT:-3}
THREE_LARGE_REPEAT=${THREE_LARGE_REPEAT:-1}
LARGE_MB=${LARGE_MB:-200}
MID_MB=${MID_MB:-60}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-ingest}
THREE_DIR=${THREE_DIR:-/tmp/posesketch-bench-node}
THREE_VERSION=${THREE_VERSION:-0.187.0}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh
LARGE_SOURCE=$CORPUS/cmu-mb/02_01.bvh
LOADER=$BUILD_DIR/posesketch-load
STAGES=$BUILD_DIR/posesketch-bench-ingest-stages
WRITES=$BUILD_DIR/posesketch-bench-ingest-writes

say() { printf '%s\n' "$*" >&2; }
die() { say "bench/ingest.sh: $*"; exit 1; }
[[ -d $CORPUS ]] || die "corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)"
mkdir -p "$TMP"

# ---- tools ---------------------------------------------------------------------
# /usr/bin/time for peak memory; node and npm (Debian's, where there are none) for three.js.
scripts/setup-deps.sh time $(command -v node >/dev/null || echo nodejs) $(command -v npm >/dev/null || echo npm)
say "bench: building posesketch-load and the stage benches in $BUILD_DIR"
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-load posesketch-bench-ingest-stages posesketch-bench-ingest-writes \
  >"$TMP/build.log" 2>&1 || { tail -n 30 "$TMP/build.log" >&2; die "build failed"; }
if [[ $(node -p "try{require('$THREE_DIR/node_modules/three/package.json').version}catch(e){''}") != "$THREE_VERSION" ]]; then
  say "bench: npm install three@$THREE_VERSION into $THREE_DIR"
  mkdir -p "$THREE_DIR"
  npm install --prefix "$THREE_DIR" --no-audit --no-fund --silent "three@$THREE_VERSION" >/dev/null
fi

# ---- inputs --------------------------------------------------------------------
mapfile -t CORPUS_FILES < <(find "$CORPUS" -name '*.bvh' | LC_ALL=C sort)
# The clips of the common CMU 31-joint layout (MANIFEST: cmu-mb, cmu-3dsmax,
# xia-style, and the two raw-CMU files in cmu-daz).
mapfile -t CMU31_FILES < <(find "$CORPUS/cmu-mb" "$CORPUS/cmu-3dsmax" "$CORPUS/xia-style" \
  "$CORPUS/cmu-daz/16_01.bvh" "$CORPUS/cmu-daz/16_02.bvh" -name '*.bvh' | LC_ALL=C sort)
LARGE=$TMP/large-02_01.bvh
MID=$TMP/mid-02_01.bvh
make_file() {  # path MB: made once, again when its size asked for changes
  local bytes=$(($2 * 1000000))
  if [[ ! -f $1 || $(stat -c %s "$1") -lt $bytes || $(stat -c %s "$1") -gt $((bytes + 100000)) ]]; then
    python3 bench/ingest_make_large.py "$LARGE_SOURCE" "$1" "$bytes" >&2
  fi
}
make_file "$LARGE" "$LARGE_MB"
make_file "$MID" "$MID_MB"

median() { sort -g | awk '{v[NR]=$1} END {if (NR % 2) print v[(NR+1)/2]; else print (v[NR/2]+v[NR/2+1])/2}'; }
bytes_of() { cat "$@" | wc -c; }

# ---- end to end: posesketch-load into a fresh database ------------------------
# (or, with FROM_DB set, into a copy of that database, made before each run and
# not timed). Prints "seconds cpu_seconds max_rss_kb frames db_bytes": the median wall time
# and CPU time (user + system, every thread) over REPEAT runs, the largest max
# RSS seen, frames imported, and the database's size.
load_case() {
  local jobs=$1; shift
  local db=$TMP/bench.db walls=() cpus=() rss=0 r wall kb user sys
  for ((r = 0; r < REPEAT; ++r)); do
    rm -f "$db" "$db-wal" "$db-shm"
    [[ -n ${FROM_DB:-} ]] && cp "$FROM_DB" "$db"
    /usr/bin/time -f '%e %M %U %S' -o "$TMP/time.txt" "$LOADER" --jobs "$jobs" "$db" "$@" \
      >"$TMP/load.log" 2>&1 || { tail -n 20 "$TMP/load.log" >&2; die "posesketch-load failed"; }
    read -r wall kb user sys <"$TMP/time.txt"
    walls+=("$wall")
    cpus+=("$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')")
    ((kb > rss)) && rss=$kb
  done
  local frames size
  frames=$(sqlite3 "$db" "SELECT total(frame_count) FROM clips;" | cut -d. -f1)
  size=$(cat "$db" "$db-wal" 2>/dev/null | wc -c)
  printf '%s %s %s %s %s\n' "$(printf '%s\n' "${walls[@]}" | median)" "$(printf '%s\n' "${cpus[@]}" | median)" \
    "$rss" "$frames" "$size"
}

# ---- three.js: BVHLoader.parse on strings already read ------------------------
three_case() {
  local repeat=$1; shift
  node --max-old-space-size=12288 bench/ingest_threejs_parse.mjs --three "$THREE_DIR" --repeat "$repeat" "$@" \
    >"$TMP/three.json" 2>"$TMP/three.log" || { tail -n 20 "$TMP/three.log" >&2; die "three.js run failed"; }
  node -e 'const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
           if (r.failures.length) console.error("three.js could not parse: " + r.failures.join("; "));
           console.log(r.seconds, r.cpu_seconds, r.frames, r.bytes, r.three)' "$TMP/three.json"
}

say "bench: corpus, --jobs 1 ($REPEAT runs)"; out=$(load_case 1 "${CORPUS_FILES[@]}"); read -r c1_s c1_cpu c1_rss c_frames c_db <<<"$out"
say "bench: corpus, --jobs 2";                out=$(load_case 2 "${CORPUS_FILES[@]}"); read -r c2_s c2_cpu c2_rss _ _ <<<"$out"
say "bench: 31-joint clips, --jobs 1";        out=$(load_case 1 "${CMU31_FILES[@]}"); read -r m_s m_cpu m_rss m_frames m_db <<<"$out"
say "bench: ${MID_MB} MB file, --jobs 1";        out=$(load_case 1 "$MID"); read -r d1_s d1_cpu d1_rss d_frames d_db <<<"$out"
say "bench: ${MID_MB} MB file, --jobs 2";        out=$(load_case 2 "$MID"); read -r d2_s d2_cpu d2_rss _ _ <<<"$out"
# A new database gets its first file in a side file, each page written once
# (loader/new_database_file.h); into a library that exists, every page goes to
# the WAL and again into the database at the checkpoint, so that readers may
# search meanwhile. The library: the corpus, imported once, untimed.
LIBRARY=$TMP/library.db
rm -f "$LIBRARY" "$LIBRARY-wal" "$LIBRARY-shm"
"$LOADER" --quiet "$LIBRARY" "${CORPUS_FILES[@]}" >"$TMP/load.log" 2>&1 || { tail -n 20 "$TMP/load.log" >&2; die "posesketch-load failed"; }
say "bench: ${MID_MB} MB file into the corpus's library, --jobs 1"
out=$(FROM_DB=$LIBRARY load_case 1 "$MID"); read -r e1_s e1_cpu e1_rss _ _ <<<"$out"
rm -f "$LIBRARY"
say "bench: ${LARGE_MB} MB file, --jobs 1";       out=$(load_case 1 "$LARGE"); read -r l1_s l1_cpu l1_rss l_frames l_db <<<"$out"
say "bench: ${LARGE_MB} MB file, --jobs 2";       out=$(load_case 2 "$LARGE"); read -r l2_s l2_cpu l2_rss _ _ <<<"$out"
say "bench: three.js, corpus ($THREE_REPEAT runs)"
out=$(three_case "$THREE_REPEAT" "${CORPUS_FILES[@]}"); read -r tc_s tc_cpu tc_frames _ three_version <<<"$out"
say "bench: three.js, 31-joint clips"
out=$(three_case "$THREE_REPEAT" "${CMU31_FILES[@]}"); read -r tm_s tm_cpu tm_frames _ _ <<<"$out"
say "bench: three.js, ${MID_MB} MB file ($THREE_REPEAT runs)"
out=$(three_case "$THREE_REPEAT" "$MID"); read -r td_s td_cpu td_frames _ _ <<<"$out"
say "bench: three.js, ${LARGE_MB} MB file ($THREE_LARGE_REPEAT run(s); minutes)"
out=$(three_case "$THREE_LARGE_REPEAT" "$LARGE"); read -r tl_s tl_cpu tl_frames _ _ <<<"$out"
say "bench: stages in memory"
"$STAGES" --repeat 5 "$CORPUS" >"$TMP/stages-corpus.txt"
"$STAGES" --repeat 5 "${CMU31_FILES[@]}" >"$TMP/stages-cmu31.txt"
"$STAGES" --repeat 3 "$MID" >"$TMP/stages-mid.txt"
say "bench: writes, statement by statement"
"$WRITES" --repeat "$REPEAT" "$TMP/writes.db" "$MID" >"$TMP/writes-mid.txt"
"$WRITES" --repeat "$REPEAT" "$TMP/writes.db" "${CORPUS_FILES[@]}" >"$TMP/writes-corpus.txt"
rm -f "$TMP/writes.db" "$TMP/writes.db-wal" "$TMP/writes.db-shm"

c_bytes=$(bytes_of "${CORPUS_FILES[@]}")
m_bytes=$(bytes_of "${CMU31_FILES[@]}")
l_bytes=$(stat -c %s "$LARGE")
d_bytes=$(stat -c %s "$MID")

# ---- report --------------------------------------------------------------------
row() {  # label wall_seconds cpu_seconds frames bytes rss_kb
  awk -v l="$1" -v s="$2" -v c="$3" -v f="$4" -v b="$5" -v k="$6" 'BEGIN {
    printf "  %-40s %7d %6.1f %7.2f %8.0f %6.1f %7.2f %9.0f %7s\n", l, f, b / 1e6, s, f / s, b / 1e6 / s,
           c, f / c, (k == "-" ? "-" : sprintf("%.0f MB", k / 1024)) }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", a / b }'; }
fps() { awk -v f="$1" -v s="$2" 'BEGIN { printf "%.0f", f / s }'; }

echo
echo "posesketch ingest benchmark  $(date -u '+%Y-%m-%d %H:%M UTC')  commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
echo "posesketch-load: median of $REPEAT runs, fresh database in $TMP; three.js $three_version under node $(node --version): parse only, strings read beforehand"
echo "CPU s = user + system time of every thread; frames/CPU-s is the figure least disturbed by other load"
echo
printf '  %-40s %7s %6s %7s %8s %6s %7s %9s %7s\n' "case" "frames" "MB" "wall s" "frames/s" "MB/s" "CPU s" "fr/CPU-s" "max RSS"
row "corpus, posesketch-load --jobs 1"        "$c1_s" "$c1_cpu" "$c_frames" "$c_bytes" "$c1_rss"
row "corpus, posesketch-load --jobs 2"        "$c2_s" "$c2_cpu" "$c_frames" "$c_bytes" "$c2_rss"
row "corpus, three.js parse"                  "$tc_s" "$tc_cpu" "$tc_frames" "$c_bytes" "-"
row "31-joint clips, posesketch-load --jobs 1" "$m_s" "$m_cpu" "$m_frames" "$m_bytes" "$m_rss"
row "31-joint clips, three.js parse"          "$tm_s" "$tm_cpu" "$tm_frames" "$m_bytes" "-"
row "${MID_MB} MB file, posesketch-load --jobs 1"    "$d1_s" "$d1_cpu" "$d_frames" "$d_bytes" "$d1_rss"
row "${MID_MB} MB file, posesketch-load --jobs 2"    "$d2_s" "$d2_cpu" "$d_frames" "$d_bytes" "$d2_rss"
row "${MID_MB} MB file into a library, --jobs 1"    "$e1_s" "$e1_cpu" "$d_frames" "$d_bytes" "$e1_rss"
row "${MID_MB} MB file, three.js parse"              "$td_s" "$td_cpu" "$td_frames" "$d_bytes" "-"
row "${LARGE_MB} MB file, posesketch-load --jobs 1"   "$l1_s" "$l1_cpu" "$l_frames" "$l_bytes" "$l1_rss"
row "${LARGE_MB} MB file, posesketch-load --jobs 2"   "$l2_s" "$l2_cpu" "$l_frames" "$l_bytes" "$l2_rss"
row "${LARGE_MB} MB file, three.js parse"             "$tl_s" "$tl_cpu" "$tl_frames" "$l_bytes" "-"
echo
echo "  end to end over three.js parse alone, frames/s (goal >= 20x), --jobs 1:"
echo "    ${MID_MB} MB file $(ratio "$td_s" "$d1_s")x (CPU $(ratio "$td_cpu" "$d1_cpu")x), ${LARGE_MB} MB file $(ratio "$tl_s" "$l1_s")x" \
     "(CPU $(ratio "$tl_cpu" "$l1_cpu")x), 31-joint clips $(ratio "$tm_s" "$m_s")x (CPU $(ratio "$tm_cpu" "$m_cpu")x)," \
     "corpus $(ratio "$tc_s" "$c1_s")x (CPU $(ratio "$tc_cpu" "$c1_cpu")x)"
echo "    into a library that exists (the corpus's; WAL, readers may search meanwhile): ${MID_MB} MB file" \
     "$(ratio "$td_s" "$e1_s")x (CPU $(ratio "$td_cpu" "$e1_cpu")x)"
echo "  31-joint frames/s end to end (goal >= 100000), --jobs 1: ${MID_MB} MB file $(fps "$d_frames" "$d1_s")" \
     "($(fps "$d_frames" "$d1_cpu") per CPU-s), ${LARGE_MB} MB file $(fps "$l_frames" "$l1_s") ($(fps "$l_frames" "$l1_cpu") per CPU-s)," \
     "31-joint clips $(fps "$m_frames" "$m_s") ($(fps "$m_frames" "$m_cpu") per CPU-s)"
echo "  peak memory: ${LARGE_MB} MB file $((l1_rss / 1024)) MB, ${MID_MB} MB file $((d1_rss / 1024)) MB ($(ratio "$l_bytes" "$d_bytes")x the bytes)"
echo "  database bytes/frame (BVH text bytes/frame): corpus $(ratio "$c_db" "$c_frames") ($(ratio "$c_bytes" "$c_frames")),"\
     "${LARGE_MB} MB file $(ratio "$l_db" "$l_frames") ($(ratio "$l_bytes" "$l_frames"))"
echo
echo "  where the time goes, ${MID_MB} MB file: the pipeline in memory (bench/ingest_stages.cpp)"
sed 's/^/  /' "$TMP/stages-mid.txt"
echo "  and the import on one thread, statement by statement (bench/ingest_writes.cpp)"
sed 's/^/  /' "$TMP/writes-mid.txt"
echo
echo "  corpus, the same two:"
sed 's/^/  /' "$TMP/stages-corpus.txt"
sed 's/^/  /' "$TMP/writes-corpus.txt"
echo "  31-joint clips, in memory:"
sed 's/^/  /' "$TMP/stages-cmu31.txt"
