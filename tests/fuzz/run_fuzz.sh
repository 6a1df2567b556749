#!/bin/sh
# Builds the model-loader fuzz target with clang (libFuzzer, ASan, UBSan) and runs it for a
# set time, seeded with the shipped models, the invalid-model test files and the regression
# files. New crashes land in $BUILD/artifacts; add each one, minimized, to
# tests/data/fuzz_regressions/ with a fix.
#
#   tests/fuzz/run_fuzz.sh [SECONDS] [BUILD_DIR]      (defaults: 600 s, build-fuzz)
#
# Needs clang and libclang-rt-dev (Debian 12: clang-14, libclang-rt-14-dev).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-600}
build=${2:-$root/build-fuzz}
cxx=${CXX:-clang++}
command -v "$cxx" >/dev/null || { echo "run_fuzz.sh: $cxx not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }

cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE= >/dev/null
cmake --build "$build" -j1 --target fuzz_model_loader

corpus=$build/corpus
mkdir -p "$corpus" "$build/artifacts"
cp "$root"/models/*.urdf "$root"/tests/data/*.urdf "$root"/tests/data/invalid/*.urdf "$corpus"/
if [ -d "$root/tests/data/fuzz_regressions" ]; then
  cp "$root"/tests/data/fuzz_regressions/* "$corpus"/ 2>/dev/null || true
fi

# -max_len: the shipped models are about 12 kB; leave room to grow them.
"$build/fuzz_model_loader" "$corpus" \
  -dict="$here/model.dict" \
  -max_total_time="$seconds" \
  -max_len=32768 \
  -timeout=10 \
  -rss_limit_mb=2048 \
  -print_final_stats=1 \
  -artifact_prefix="$build/artifacts/" 2>&1 | tee "$build/last_run.log" | grep -v '^#[0-9]*[[:space:]]*\(NEW\|REDUCE\|pulse\)' || true
echo "run_fuzz.sh: log in $build/last_run.log, findings (if any) in $build/artifacts/"
ls "$build/artifacts"
