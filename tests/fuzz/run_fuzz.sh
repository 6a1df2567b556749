#!/bin/sh
# Builds the model-loader fuzz target with clang (libFuzzer, ASan, UBSan) in a build folder of
# its own and runs it for a set time on its corpus: the shipped models, the test models, the
# seeds with faults, geometry meshes, a grid drive and a rear drum, the invalid-model files and the fuzz regressions, copied into BUILD_DIR/corpus, where the inputs
# libFuzzer finds interesting accumulate from run to run. Exits 0 when the time ran out with no
# finding, non-zero when the build fails or the target crashed, hung, leaked or tripped a
# sanitizer; the finding is then in BUILD_DIR/artifacts/ (tests/fuzz/README.md says what to do
# with it). CI runs it with 60 s.
#
#   tests/fuzz/run_fuzz.sh [SECONDS] [BUILD_DIR]      (defaults: 60 s, build-fuzz)
#
# Environment: CXX (default clang++), SHEARER_SIMBODY (debian or release, default debian: the
# loader never runs Simbody, and the project's cmake/SimbodyNdebug.cmake sets NDEBUG as that
# library has it), JOBS (parallel compile jobs, default 2).
# Needs the Debian 12 packages clang and libclang-rt-14-dev.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=${1:-60}
build=${2:-$root/build-fuzz}
cxx=${CXX:-clang++}
case $seconds in
  '' | *[!0-9]*)
    echo "run_fuzz.sh: SECONDS must be a whole number of seconds, got '$seconds'" >&2
    exit 2
    ;;
esac
command -v "$cxx" >/dev/null || {
  echo "run_fuzz.sh: $cxx not found (Debian 12: apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
}

cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" \
  -DSHEARER_SIMBODY="${SHEARER_SIMBODY:-debian}" >"$build.configure.log" 2>&1 || {
  cat "$build.configure.log" >&2
  echo "run_fuzz.sh: configuring the fuzz build failed" >&2
  exit 1
}
rm -f "$build.configure.log"
cmake --build "$build" -j "${JOBS:-2}" --target fuzz_model_loader

corpus=$build/corpus
mkdir -p "$corpus" "$build/artifacts"
cp "$root"/models/*.urdf "$root"/tests/data/*.urdf "$root"/tests/data/seeds/*.urdf \
  "$root"/tests/data/invalid/*.urdf "$root"/tests/data/fuzz_regressions/*.urdf "$corpus"/

log=$build/last_run.log
# -max_len: the shipped models are about 12 kB; leave room to grow them.
status=0
UBSAN_OPTIONS=print_stacktrace=1 "$build/fuzz_model_loader" "$corpus" \
  -dict="$here/model.dict" \
  -max_total_time="$seconds" \
  -max_len=32768 \
  -timeout=10 \
  -rss_limit_mb=2048 \
  -print_final_stats=1 \
  -artifact_prefix="$build/artifacts/" >"$log" 2>&1 || status=$?
grep -v '^#[0-9]*[[:space:]]*\(NEW\|REDUCE\|pulse\)' "$log" || true
if [ "$status" -ne 0 ]; then
  echo "run_fuzz.sh: the fuzz target failed (exit $status): log in $log, the input in" \
    "$build/artifacts/:" >&2
  ls "$build/artifacts" >&2
  exit 1
fi
echo "run_fuzz.sh: ${seconds} s without a finding; log in $log"
