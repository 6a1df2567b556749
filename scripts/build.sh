#!/usr/bin/env bash
# Configures and builds the project with CMake preset PRESET (default: "default", on the
# Release Simbody of scripts/build-simbody.sh, which it builds first if it is missing;
# "debian": on Debian's Simbody package).
#
# usage: scripts/build.sh [PRESET]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-default}
[ "$preset" = debian ] || [ "$preset" = debug ] || scripts/build-simbody.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
