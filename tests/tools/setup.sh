#!/usr/bin/env bash
# ctest's fixture "tools" (the test tools.setup): installs what the client,
# packaging and replication tests run, only what is missing.
#  - Debian packages, through scripts/setup-deps.sh: python3-apsw and
#    sqlite-utils (clients), dpkg-dev (dpkg-shlibdeps, for cpack's Depends),
#    node and npm;
#  - npm packages at the versions tests/tools/package.json pins (better-sqlite3
#    and libsql, which embed their own SQLite, and Litestream's binary), into
#    BUILD/node/tools, outside the source tree. better-sqlite3 is compiled
#    (--build-from-source: its prebuilt binaries live outside the npm registry,
#    which is all these machines reach): about 1.5 CPU-minutes, 2.5 to 3
#    minutes of the first run on a fresh build tree; later runs find it
#    installed.
#
#   tests/tools/setup.sh BUILD_DIR
set -euo pipefail
SOURCE=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=$(cd "$1" && pwd)

extra=(python3-apsw sqlite-utils dpkg-dev)
command -v node >/dev/null || extra+=(nodejs)
command -v npm >/dev/null || extra+=(npm)
"$SOURCE/scripts/setup-deps.sh" "${extra[@]}"

NODE_DIR=$BUILD/node/tools
# The pins as installed last, written only after npm succeeded.
if ! cmp -s "$SOURCE/tests/tools/package.json" "$NODE_DIR/installed-package.json"; then
  echo "tools: npm install of tests/tools/package.json into $NODE_DIR"
  rm -rf "$NODE_DIR"
  mkdir -p "$NODE_DIR"
  cp "$SOURCE/tests/tools/package.json" "$NODE_DIR/package.json"
  JOBS=max npm install --prefix "$NODE_DIR" --no-audit --no-fund --loglevel=error --build-from-source
  cp "$SOURCE/tests/tools/package.json" "$NODE_DIR/installed-package.json"
fi
node -e '
  const dir = process.argv[1];
  for (const name of Object.keys(require(dir + "/package.json").dependencies))
    console.log("tools: " + name + " " + require(dir + "/node_modules/" + name + "/package.json").version);
' "$NODE_DIR"
