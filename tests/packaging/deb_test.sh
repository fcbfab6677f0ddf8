#!/usr/bin/env bash
# ctest's packaging.deb: what `cmake --install` and `cpack -G DEB` make of
# the build tree (packaging/CMakeLists.txt), installed into a scratch root
# with dpkg -x and used from there as a user would:
#  - the two packages, posesketch and posesketch-dbgsym, at the project's
#    version, with Depends from the binaries (libsqlite3-0 among them);
#  - the same files as `cmake --install --prefix`;
#  - every binary stripped, its debug information in the dbgsym package
#    under lib/debug/.build-id/ by the binary's build ID;
#  - every program answers --version with the project's version, and --help;
#  - the installed programs write and import the demo clips, and the stock
#    sqlite3 shell loads the extension by its installed path and runs the
#    installed T-pose example, whose first row is the README's.
#
#   tests/packaging/deb_test.sh BUILD_DIR VERSION PROGRAM...
set -euo pipefail
BUILD=$(cd "$1" && pwd)
VERSION=$2
shift 2
PROGRAMS=("$@")
WORK=$(mktemp -d "${TMPDIR:-/tmp}/posesketch-packaging-XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "packaging.deb: $*" >&2; exit 1; }
say() { echo "packaging.deb: $*"; }

cmake --install "$BUILD" --prefix "$WORK/prefix" >"$WORK/install.log" \
  || { cat "$WORK/install.log"; fail "cmake --install failed"; }
(cd "$BUILD" && cpack -G DEB -B "$WORK/packages") >"$WORK/cpack.log" 2>&1 \
  || { cat "$WORK/cpack.log"; fail "cpack -G DEB failed"; }
arch=$(dpkg --print-architecture)
deb=$WORK/packages/posesketch_${VERSION}_$arch.deb
dbgsym=$WORK/packages/posesketch-dbgsym_${VERSION}_$arch.deb
[[ -f $deb && -f $dbgsym ]] || fail "expected $(basename "$deb") and $(basename "$dbgsym"); cpack made: $(ls "$WORK/packages")"
[[ $(dpkg-deb -f "$deb" Package) == posesketch && $(dpkg-deb -f "$deb" Version) == "$VERSION" ]] \
  || fail "$(basename "$deb"): Package $(dpkg-deb -f "$deb" Package), Version $(dpkg-deb -f "$deb" Version)"
depends=$(dpkg-deb -f "$deb" Depends)
[[ $depends == *"libsqlite3-0 (>= 3.38.0)"* ]] || fail "Depends lacks libsqlite3-0 (>= 3.38.0): $depends"
say "$(basename "$deb") ($(stat -c %s "$deb") bytes; Depends: $depends), $(basename "$dbgsym") ($(stat -c %s "$dbgsym") bytes)"

ROOT=$WORK/root
dpkg -x "$deb" "$ROOT"
dpkg -x "$dbgsym" "$ROOT"
USR=$ROOT/usr
diff -u <(cd "$WORK/prefix" && find . -type f | sort) <(cd "$USR" && find . -type f | sort) \
  || fail "the packages' files differ from cmake --install's (above)"

binaries=(lib/posesketch/posesketch.so)
for program in "${PROGRAMS[@]}"; do binaries+=("bin/$program"); done
for binary in "${binaries[@]}"; do
  file=$USR/$binary
  [[ -f $file ]] || fail "$binary is not installed"
  ! readelf -S "$file" | grep -q '\.debug_info' || fail "$binary is not stripped"
  id=$(readelf -n "$file" | sed -n 's/^ *Build ID: //p')
  debug=$USR/lib/debug/.build-id/${id:0:2}/${id:2}.debug
  [[ -n $id && -f $debug ]] || fail "$binary: no debug file for build ID '$id'"
  readelf -S "$debug" 2>/dev/null | grep -q '\.debug_info' || fail "$debug holds no .debug_info"
  say "$binary: $(stat -c %s "$file") bytes stripped, debug information $(stat -c %s "$debug") bytes"
done
debug_files=$(find "$USR/lib/debug" -type f | wc -l)
((debug_files == ${#binaries[@]})) || fail "$debug_files debug files for ${#binaries[@]} binaries"

for program in "${PROGRAMS[@]}"; do
  version_line=$("$USR/bin/$program" --version)
  [[ $version_line == "$program $VERSION" || $version_line == "$program $VERSION "* ]] \
    || fail "$program --version printed '$version_line', not '$program $VERSION'"
  "$USR/bin/$program" --help | grep -q "^usage: $program" || fail "$program --help printed no usage"
  say "$version_line"
done

"$USR/bin/posesketch-demo-clips" "$WORK/clips" >/dev/null
"$USR/bin/posesketch-load" --quiet "$WORK/demo.db" "$WORK/clips"
shell() { sqlite3 -bail "$WORK/demo.db" -cmd ".load $USR/lib/posesketch/posesketch" "$@"; }
[[ $(shell "SELECT posesketch_version()") == "$VERSION" ]] || fail "posesketch_version() is not $VERSION"
first=$(sed '/^\.mode/d' "$USR/share/posesketch/examples/t_pose.sql" | shell | head -n 1)
[[ $first == "1|t_pose|0-89|5|1|3.0|0" ]] || fail "the installed T-pose example's first row: '$first'"
say "the sqlite3 shell loads $USR/lib/posesketch/posesketch; the T-pose example's first row: $first"
