#!/usr/bin/env bash
# Builds the libFuzzer targets (clang; the whole build under ASan + UBSan)
# and runs each for SECONDS seconds (default 10), seeded from
# tests/fuzz/inputs/<target> and, for the two BVH targets, the first frames
# of one clip of each rig in ../shared/data/bvh when it is there. Stops at
# the first crash, hang (an input taking over 10 s) or leak, whose input
# libFuzzer saves as $BUILD_DIR/crash-..., timeout-... or leak-...; once the
# bug is fixed, keep that input in tests/fuzz/inputs/<target>/, where the
# test suite replays it (fuzz_regressions_test).
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 600 ingest
#   BUILD_DIR (default build-fuzz)
# Inputs that grew coverage are kept between runs in $BUILD_DIR/corpus/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(bvh_reader ingest sketch search_options index_config role_overrides index_image)
BUILD_DIR=${BUILD_DIR:-build-fuzz}

# libFuzzer comes with clang's runtime (Debian: libclang-rt-14-dev).
scripts/setup-deps.sh clang libclang-rt-14-dev

CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPOSESKETCH_FUZZ=ON >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target "${targets[@]/%/_fuzz}"

# Seeds of real rigs: each rig's smallest clip cut to its first 10 frames.
rigs="$BUILD_DIR/rig-seeds"
rm -rf "$rigs" && mkdir -p "$rigs"
shared=../shared/data/bvh
if [[ -d $shared ]]; then
  for dir in "$shared"/*/; do
    clip=$(ls -S "$dir"*.bvh 2>/dev/null | tail -n 1) || continue
    [[ -n $clip ]] || continue
    awk 'motion && /^[ \t]*Frames/ { print "Frames: 10"; next }
         { print } /^[ \t]*MOTION/ { motion = 1 } /^[ \t]*Frame Time/ { rows = 1; next }
         rows && ++n >= 10 { exit }' "$clip" > "$rigs/$(basename "$dir").bvh"
  done
else
  echo "fuzz: $shared not found; seeding from tests/fuzz/inputs only"
fi

total=0
for target in "${targets[@]}"; do
  corpus="$BUILD_DIR/corpus/$target"
  mkdir -p "$corpus"
  seeds=(tests/fuzz/inputs/"$target")
  max_len=4096
  if [[ $target == bvh_reader || $target == ingest ]]; then
    seeds+=("$rigs")
    max_len=65536
  fi
  log="$BUILD_DIR/$target.log"
  if ! "$BUILD_DIR/${target}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
         -print_final_stats=1 -artifact_prefix="$BUILD_DIR/" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz: $target failed; see $log" >&2
    exit 1
  fi
  runs=$(awk '/stat::number_of_executed_units/ { print $2 }' "$log")
  printf 'fuzz: %-15s %9s executions in %ss, no crash, hang or leak\n' "$target" "$runs" "$seconds"
  total=$((total + runs))
done
echo "fuzz: $total executions in all"
