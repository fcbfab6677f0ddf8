#!/usr/bin/env bash
# Installs the Debian packages the build and tests need, only those missing,
# and the packages named as arguments (scripts/test.sh adds chromium,
# scripts/fuzz.sh clang and its runtime, tests/tools/setup.sh what the script
# tests run).
set -euo pipefail
needed=(cmake g++ make pkg-config sqlite3 libsqlite3-dev libglm-dev nlohmann-json3-dev libgtest-dev googletest libtinyxml2-dev libcpp-httplib-dev python3 "$@")
missing=()
for pkg in "${needed[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
