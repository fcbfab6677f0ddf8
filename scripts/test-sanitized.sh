#!/usr/bin/env bash
# Builds with AddressSanitizer and UBSan (POSESKETCH_SANITIZE: any undefined
# behaviour or memory error stops the program) and runs the whole test suite
# on that build through scripts/test.sh, the extension loaded into the
# sqlite3 shell and python3 included. The benchmarks are left out of this
# build (their own tests too). Built at -O1 with line tables only and
# assertions on: under the sanitizers about half the compile time of -O2 -g,
# and reports still name file and line.
#   BUILD_DIR (default build-sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-deps.sh
export BUILD_DIR=${BUILD_DIR:-build-sanitize} BUILD_TYPE=Debug
# The cache keeps these for scripts/test.sh's own configure of the same directory.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DPOSESKETCH_SANITIZE=ON \
  -DPOSESKETCH_BENCH=OFF >/dev/null
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
scripts/test.sh "$@"
