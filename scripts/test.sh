#!/usr/bin/env bash
# The README's second command: build, then run the whole test suite with ctest.
# usage: scripts/test.sh [PRESET] [ctest arguments...]   (PRESET: default or debian)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=default
if [ $# -gt 0 ] && [[ $1 != -* ]]; then
  preset=$1
  shift
fi
scripts/build.sh "$preset"
ctest --preset "$preset" "$@"
