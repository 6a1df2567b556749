#!/usr/bin/env bash
# Configures and builds the project in build/ (CMake preset "default": -O2, NDEBUG off).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)"
