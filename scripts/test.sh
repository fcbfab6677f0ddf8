#!/usr/bin/env bash
# Builds everything, installs what the tests need (chromium), and runs every
# test. Tests that need ../shared/data skip, saying so, where it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
scripts/setup-test-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" "$@"
