#!/usr/bin/env bash
# Load test of posesketch-serve on loopback, one command:
#
#   bench/serve.sh            the 1M-frame database of the search benchmark
#
#  - the database: the shared corpus imported 12 times (987,432 frames;
#    bench/search/build_databases.sh, the search benchmark's, kept in
#    BENCH_TMP and reused);
#  - posesketch-serve with 8 worker threads (--threads), on 127.0.0.1, a
#    free port;
#  - wrk (Debian's, installed when missing) with CLIENTS connections for
#    SECONDS seconds: first GET /api/info, the baseline (HTTP and JSON, no
#    search), then POST /api/search over the search benchmark's 55 drawings,
#    12 results a page with each result's pose, as the page asks;
#  - requests/s and latency p50 / p90 / p99 of both, the server's resident
#    memory sampled every 0.2 s (after a warm-up on every connection until it
#    stops growing, its lowest and highest under load, at the end) and how
#    many times it read the index (once: every worker shares it).
#
# Settings (environment): BUILD_DIR (build), BENCH_TMP (/tmp/posesketch-bench-search),
# CLIENTS (8), SECONDS_PER_RUN (10), THREADS (8), WRK_THREADS (2),
# POSESKETCH_SHARED_DIR (../shared). The machine's two cores serve wrk and
# the server alike: the figures are what one box does for itself.
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD_DIR=${BUILD_DIR:-build}
TMP=${BENCH_TMP:-/tmp/posesketch-bench-search}
CLIENTS=${CLIENTS:-8}
RUN_SECONDS=${SECONDS_PER_RUN:-10}
THREADS=${THREADS:-8}
WRK_THREADS=${WRK_THREADS:-2}
SHARED=${POSESKETCH_SHARED_DIR:-$(cd .. && pwd)/shared}
CORPUS=$SHARED/data/bvh

say() { printf '%s\n' "$*" >&2; }
[[ -d $CORPUS ]] || { say "bench/serve.sh: corpus not found at $CORPUS (set POSESKETCH_SHARED_DIR)"; exit 1; }
scripts/setup-deps.sh wrk  # and sqlite3, which the build needs too
mkdir -p "$TMP"

say "bench: building posesketch-serve, posesketch-load and posesketch-bench-search in $BUILD_DIR"
BUILD_DIR="$BUILD_DIR" scripts/build.sh --target posesketch-serve posesketch-load posesketch-bench-search \
  >"$TMP/serve-build.log" 2>&1 || { tail -n 30 "$TMP/serve-build.log" >&2; say "bench/serve.sh: build failed"; exit 1; }
bench/search/build_databases.sh "$BUILD_DIR/posesketch-load" "$CORPUS" "$TMP" 12 12 >"$TMP/serve-databases.txt"
DB=$(cat "$TMP/serve-databases.txt")
SKETCHES=$TMP/serve-sketches.jsonl
"$BUILD_DIR/posesketch-bench-search" "$DB" --dump-sketches "$SKETCHES"

"$BUILD_DIR/posesketch-serve" "$DB" --port 0 --threads "$THREADS" --quiet >"$TMP/serve.out" 2>"$TMP/serve.err" &
SERVER=$!
trap 'kill $SERVER 2>/dev/null || true' EXIT
for _ in $(seq 300); do
  grep -q 'open http' "$TMP/serve.out" 2>/dev/null && break
  kill -0 $SERVER 2>/dev/null || { cat "$TMP/serve.err" >&2; say "bench/serve.sh: the server did not start"; exit 1; }
  sleep 0.1
done
URL=$(sed -n 's/.*open \(http:[^ ]*\).*/\1/p' "$TMP/serve.out")
say "bench: serving ${DB##*/} at $URL"

rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$SERVER/status"; }
info() { /usr/bin/python3 -c "import json, sys, urllib.request; print(json.load(urllib.request.urlopen(sys.argv[1] + 'api/info'))[sys.argv[2]])" "$URL" "$1"; }

# Warm-up, on every connection, until the server's memory stops growing (at
# most six passes of 5 s): the first search reads the index, the first of each
# part set builds its combinations (seconds at 1M frames, finishing after a
# pass's clients have gone), each worker opens its connection and fills its
# clip cache.
warm_kb=0
for pass in 1 2 3 4 5 6; do
  SKETCHES=$SKETCHES wrk -t"$WRK_THREADS" -c"$CLIENTS" -d5s -s bench/serve/search_requests.lua "$URL" >/dev/null
  sleep 1
  now_kb=$(rss_kb)
  say "bench: warm-up pass $pass: $((now_kb / 1024)) MB"
  ((now_kb - warm_kb < now_kb / 100)) && { warm_kb=$now_kb; break; }
  warm_kb=$now_kb
done

sample_rss() {  # the server's RSS every 0.2 s while $1 runs
  local out=$1; shift
  : >"$out"
  ( while kill -0 $SERVER 2>/dev/null; do rss_kb >>"$out"; sleep 0.2; done ) &
  local sampler=$!
  "$@"
  kill $sampler 2>/dev/null || true
  wait $sampler 2>/dev/null || true
}

run_wrk() {  # name, url, then wrk's other arguments
  local name=$1 url=$2; shift 2
  sample_rss "$TMP/serve-rss-$name.txt" \
    wrk -t"$WRK_THREADS" -c"$CLIENTS" -d"${RUN_SECONDS}s" --latency "$@" "$url" >"$TMP/serve-wrk-$name.txt"
}
say "bench: GET /api/info, $CLIENTS connections, ${RUN_SECONDS} s"
run_wrk info "${URL}api/info"
say "bench: POST /api/search, $CLIENTS connections, ${RUN_SECONDS} s"
SKETCHES=$SKETCHES run_wrk search "$URL" -s bench/serve/search_requests.lua
end_kb=$(rss_kb)
loads=$(info index_loads)
frames=$(info frames)

kill -TERM $SERVER
wait $SERVER && stopped="exit 0" || stopped="exit $?"
trap - EXIT

field() {  # wrk output file, what: rps | 50% | 90% | 99%
  if [[ $2 == rps ]]; then awk '/^Requests\/sec/ {print $2}' "$1"
  else awk -v p="$2" '$1 == p {print $2}' "$1"; fi
}
peak_kb=$(sort -n "$TMP/serve-rss-search.txt" | tail -1)
low_kb=$(sort -n "$TMP/serve-rss-search.txt" | head -1)
mb() { awk -v k="$1" 'BEGIN {printf "%.0f", k / 1024}'; }

echo "### posesketch-serve on loopback: $CLIENTS connections, ${RUN_SECONDS} s a run, $THREADS worker threads, $frames frames"
echo
echo "| request | requests/s | p50 | p90 | p99 | non-2xx |"
echo "|---|---:|---:|---:|---:|---|"
for name in info search; do
  f=$TMP/serve-wrk-$name.txt
  [[ $name == info ]] && what="GET /api/info (baseline)" || what="POST /api/search, 12 results with poses"
  errors=$(sed -n 's/^non-2xx answers: \([0-9]*\).*/\1/p' "$f"); errors=${errors:-$(awk '/Non-2xx/ {print $NF}' "$f")}
  echo "| $what | $(field "$f" rps) | $(field "$f" 50%) | $(field "$f" 90%) | $(field "$f" 99%) | ${errors:-0} |"
done
echo
search_rps=$(field "$TMP/serve-wrk-search.txt" rps) info_rps=$(field "$TMP/serve-wrk-info.txt" rps)
echo "Searches a second are $(awk -v s="$search_rps" -v i="$info_rps" 'BEGIN {printf "%.2f", s / i}')× the baseline's requests."
echo "Server memory: $(mb "$warm_kb") MB after the warm-up, $(mb "$low_kb") to $(mb "$peak_kb") MB under load" \
  "($(wc -l <"$TMP/serve-rss-search.txt") samples), $(mb "$end_kb") MB after it;"
echo "index reads: $loads (for $THREADS worker connections); stopped on SIGTERM: $stopped."
