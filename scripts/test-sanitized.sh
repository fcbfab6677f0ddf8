#!/usr/bin/env bash
# Builds with AddressSanitizer and UBSan (POSESKETCH_SANITIZE: any undefined
# behaviour or memory error stops the program) and runs the whole test suite
# on that build, the extension loaded into the sqlite3 shell and python3
# included. The benchmarks are left out of this build (their own tests too).
# Built at -O1 with line tables only and assertions on: under the sanitizers
# about half the compile time of -O2 -g, and reports still name file and line.
#   BUILD_DIR (default build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-deps.sh
BUILD_DIR=${BUILD_DIR:-build-sanitize}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DPOSESKETCH_SANITIZE=ON \
  -DPOSESKETCH_BENCH=OFF >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" "$@"
