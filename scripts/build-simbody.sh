#!/usr/bin/env bash
# Builds Simbody in Release (with NDEBUG) from Debian's own source package, into a cached
# prefix outside the checkout that the project's CMake finds (SHEARER_SIMBODY_PREFIX, default
# ~/.cache/shearer-sim/simbody-3.7-release, or under $XDG_CACHE_HOME), so every clone on the
# machine shares one build. Debian's binary package keeps every debug check of
# Simbody (it is configured with CMAKE_BUILD_TYPE=None); the Release build evaluates the
# drive train about twice as fast (bench/README.md). A second run finds the cached prefix
# and builds nothing.
#
# The source package comes through apt with a private configuration (a deb-src line for the
# Debian archive the machine's apt sources already name), so the system's apt setup is not
# touched. Tests, examples and the visualizer of Simbody are not built.
#
# usage: scripts/build-simbody.sh [--print-prefix]
set -euo pipefail
home=${HOME:-$(getent passwd "$(id -u)" | cut -d: -f6)}
cache=${XDG_CACHE_HOME:-$home/.cache}/shearer-sim
prefix=${SHEARER_SIMBODY_PREFIX:-$cache/simbody-3.7-release}
stamp=$prefix/.shearer-simbody-release
if [ "${1:-}" = "--print-prefix" ]; then
  echo "$prefix"
  exit 0
fi
if [ -f "$stamp" ]; then
  echo "build-simbody: Release Simbody already built in $prefix ($(cat "$stamp"))"
  exit 0
fi

work=$cache/simbody-work
rm -rf "$work"
mkdir -p "$work/lists/partial" "$work/src"

# The Debian archive and suite the system's apt sources name (deb822 or one-line format).
uri=$(grep -hE '^URIs:' /etc/apt/sources.list.d/*.sources 2>/dev/null | grep -m1 debian.org/debian |
  awk '{print $2}' || true)
suite=$(grep -hE '^Suites:' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -n1 |
  awk '{print $2}' || true)
if [ -z "$uri" ] && [ -f /etc/apt/sources.list ]; then
  uri=$(grep -m1 -E '^deb .*debian.org/debian ' /etc/apt/sources.list | awk '{print $2}' || true)
  suite=$(grep -m1 -E '^deb .*debian.org/debian ' /etc/apt/sources.list | awk '{print $3}' || true)
fi
uri=${uri:-http://deb.debian.org/debian}
suite=${suite:-bookworm}
echo "deb-src $uri $suite main" >"$work/sources.list"
apt_private=(-o "Dir::Etc::SourceList=$work/sources.list" -o "Dir::Etc::SourceParts=/nonexistent"
  -o "Dir::State::Lists=$work/lists" -o "Debug::NoLocking=1")

echo "build-simbody: fetching Debian's simbody source package from $uri $suite"
apt-get -qq "${apt_private[@]}" update
(cd "$work/src" && apt-get -qq "${apt_private[@]}" source simbody)
srcdir=$(find "$work/src" -maxdepth 1 -mindepth 1 -type d -name 'simbody-*' | head -n1)
[ -n "$srcdir" ] || {
  echo "build-simbody: the source package did not unpack into $work/src" >&2
  exit 1
}
version=$(basename "$srcdir")

jobs=$(nproc)
echo "build-simbody: building $version in Release into $prefix on $jobs cores"
echo "build-simbody: this is a one-time build: about 5 minutes on 2 idle cores (278 s measured), up to 15 on a busy machine"
start=$(date +%s)
cmake -S "$srcdir" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DBUILD_TESTING=OFF -DBUILD_EXAMPLES=OFF \
  -DBUILD_VISUALIZER=OFF -DSIMBODY_VISUALIZER_INSTALL_DIR="$prefix/libexec/simbody" \
  -DCMAKE_INSTALL_LIBDIR=lib >"$work/configure.log" 2>&1 || {
  echo "build-simbody: configuring Simbody failed; see $work/configure.log" >&2
  exit 1
}
# Progress: make prints "[ NN%]" lines; show one line a step of ten percent.
last=-10
while IFS= read -r line; do
  echo "$line" >>"$work/build.log"
  if [[ $line =~ ^\[\ *([0-9]+)%\] ]]; then
    p=${BASH_REMATCH[1]}
    if [ "$p" -ge $((last + 10)) ]; then
      last=$((p - p % 10))
      echo "build-simbody: $last % after $(($(date +%s) - start)) s"
    fi
  fi
done < <(cmake --build "$work/build" -j "$jobs" 2>&1; echo "exit status $?")
grep -q '^exit status 0$' "$work/build.log" || {
  echo "build-simbody: the build failed; see $work/build.log" >&2
  exit 1
}
cmake --install "$work/build" >"$work/install.log"
echo "$version, Release, built $(date -u +%Y-%m-%d) in $(($(date +%s) - start)) s" >"$stamp"
rm -rf "$work"
echo "build-simbody: done: $(cat "$stamp")"
