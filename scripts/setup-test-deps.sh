#!/usr/bin/env bash
# Installs what the tests need beyond the build, only what is missing:
# Debian's chromium (the screenshot of the pictures) and, when there is no
# node or npm at all, Debian's (the three.js peer test fetches npm's three
# itself). Nothing downloads a browser of its own.
set -euo pipefail
missing=()
dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q "install ok installed" || missing+=(chromium)
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi
