#!/usr/bin/env bash
# Builds everything, installs what the tests need (chromium), and runs every
# test. Tests that need ../shared/data skip, saying so, where it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# The screenshot test's browser; node and npm where there are none (the
# three.js peer test fetches npm's three itself). Nothing downloads a browser.
extra=(chromium)
command -v node >/dev/null || extra+=(nodejs)
command -v npm >/dev/null || extra+=(npm)
scripts/setup-deps.sh "${extra[@]}"
BUILD_DIR=${BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)" "$@"
