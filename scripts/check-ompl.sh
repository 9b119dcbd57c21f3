#!/usr/bin/env bash
# Builds the project against another OMPL than Debian's 1.5.2 (by default OMPL 1.7.0, what
# ROS 2 Humble and Jazzy ship; OMPL 2.0.2 with --prefix /opt/ompl-2.0.2 --tarball
# ompl-2.0.2.tar.gz) and runs the whole test suite there. Not part of .ci/run.
#
#   scripts/check-ompl.sh [--prefix DIR] [--tarball FILE] [--build-dir DIR] [--jobs J]
#
# --prefix (or DMG_OMPL_PREFIX, default /opt/ompl-1.7.0) is where that OMPL is installed. When
# it holds no OMPL yet, it is built once from --tarball (or DMG_OMPL_TARBALL): a source release
# of OMPL (github.com/ompl/ompl/releases), core library only, about 10 minutes on 2 cores;
# later runs reuse it. A ROS 2 installation works the same way: --prefix /opt/ros/jazzy.
# The project is configured with CMAKE_PREFIX_PATH=<prefix> in its own build folder (default
# build-ompl, or DMG_OMPL_BUILD_DIR), and the script checks that it really found the OMPL of
# the prefix before it builds, then runs ctest and prints the OMPL version and the counts.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PREFIX=${DMG_OMPL_PREFIX:-/opt/ompl-1.7.0}
TARBALL=${DMG_OMPL_TARBALL:-}
BUILD=${DMG_OMPL_BUILD_DIR:-$ROOT/build-ompl}
JOBS=${DMG_OMPL_JOBS:-$(nproc)}

die() { echo "check-ompl: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) PREFIX=${2:?--prefix needs a folder}; shift 2 ;;
    --tarball) TARBALL=${2:?--tarball needs a file}; shift 2 ;;
    --build-dir) BUILD=${2:?--build-dir needs a folder}; shift 2 ;;
    --jobs) JOBS=${2:?--jobs needs a count}; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$JOBS" =~ ^[0-9]+$ && "$JOBS" -ge 1 ]] || die "--jobs: expected a count >= 1, got '$JOBS'"

config=$(find "$PREFIX" -name omplConfig.cmake -path '*ompl*' 2>/dev/null | head -1 || true)
if [ -z "$config" ]; then
  [ -n "$TARBALL" ] || die "no OMPL in $PREFIX (no omplConfig.cmake) and no --tarball to build one from"
  [ -f "$TARBALL" ] || die "--tarball: $TARBALL is not a file"
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  echo "check-ompl: building OMPL from $TARBALL into $PREFIX (core library only; logs in $work)"
  tar -xzf "$TARBALL" -C "$work"
  src=$(find "$work" -maxdepth 2 -name CMakeLists.txt -printf '%h\n' | head -1)
  [ -n "$src" ] || die "$TARBALL holds no CMakeLists.txt at its top"
  cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX" \
    -DOMPL_BUILD_PYBINDINGS=OFF -DOMPL_BUILD_PYTESTS=OFF -DOMPL_BUILD_DEMOS=OFF -DOMPL_BUILD_TESTS=OFF \
    -DOMPL_REGISTRATION=OFF -DCMAKE_DISABLE_FIND_PACKAGE_Doxygen=ON -DCMAKE_DISABLE_FIND_PACKAGE_spot=ON \
    >"$work/configure.log" 2>&1 || { tail -30 "$work/configure.log" >&2; die "OMPL configure failed"; }
  cmake --build "$work/build" -j "$JOBS" >"$work/build.log" 2>&1 ||
    { tail -30 "$work/build.log" >&2; die "OMPL build failed"; }
  cmake --install "$work/build" >"$work/install.log" 2>&1 || die "OMPL install into $PREFIX failed"
  config=$(find "$PREFIX" -name omplConfig.cmake -path '*ompl*' | head -1)
fi
ompl_dir=$(dirname "$config")
echo "check-ompl: OMPL config $config"

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$PREFIX" "${launcher[@]}" \
  >"$BUILD.configure.log" 2>&1 || { tail -30 "$BUILD.configure.log" >&2; die "configure failed"; }
found=$(sed -n 's/^ompl_DIR:[A-Z]*=//p' "$BUILD/CMakeCache.txt")
[ "$(cd "$found" && pwd -P)" = "$(cd "$ompl_dir" && pwd -P)" ] ||
  die "the build found OMPL in '$found', not the prefix's '$ompl_dir'"
version=$(sed -n 's/^#define OMPL_VERSION "\(.*\)"/\1/p' "$(find "$PREFIX" -path '*ompl/config.h' | head -1)")
echo "check-ompl: building against OMPL ${version:-?} in $BUILD"
cmake --build "$BUILD" -j "$JOBS" >"$BUILD/build.log" 2>&1 ||
  { grep -m 20 -E 'error|Error' "$BUILD/build.log" >&2; die "build failed against OMPL ${version:-?} (see $BUILD/build.log)"; }
status=0
ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" >"$BUILD/ctest.log" 2>&1 || status=1
summary=$(grep -E 'tests passed|tests failed' "$BUILD/ctest.log" | tail -1)
grep -A200 'The following tests FAILED' "$BUILD/ctest.log" >&2 || true
echo "check-ompl: OMPL ${version:-?}: ${summary:-ctest printed no summary (see $BUILD/ctest.log)}"
# The consumer test builds an outside project against the installed package and this OMPL.
consumer=$(grep -E 'Test +#[0-9]+: consumer_find_package ' "$BUILD/ctest.log" | grep -oE 'Passed|\*\*\*[A-Za-z]+|Failed' | head -1 || true)
echo "check-ompl: consumer_find_package (find_package(dmg) with this OMPL): ${consumer:-not run}"
exit "$status"
