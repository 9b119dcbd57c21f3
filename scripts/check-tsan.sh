#!/usr/bin/env bash
# ThreadSanitizer run of the multi-threaded tests: the SE(2) grid-first validity checker, the
# density IK sampler and the density-guided arm samplers, each used by 8 threads on shared
# objects and compared with one thread (tests/ompl/test_thread_safety.cpp, and the EightThreads*
# tests of test_arm_planning, test_joint_angle_state_space and test_arm_grid_checker). Builds with
# DMG_SANITIZE_THREAD=ON into its own folder (default build-tsan, or DMG_TSAN_BUILD_DIR;
# reused, ccache when present), prints one line per test and exits non-zero on any
# ThreadSanitizer report or test failure.
#
#   scripts/check-tsan.sh [--jobs J] [--build-dir DIR]
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${DMG_TSAN_BUILD_DIR:-$ROOT/build-tsan}
JOBS=${DMG_TSAN_JOBS:-2}

die() { echo "check-tsan: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) JOBS=${2:?--jobs needs a count}; shift 2 ;;
    --build-dir) BUILD=${2:?--build-dir needs a folder}; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$JOBS" =~ ^[0-9]+$ && "$JOBS" -ge 1 ]] || die "--jobs: expected a count >= 1, got '$JOBS'"
# shellcheck source=sanitizer-tools.sh
source "$ROOT/scripts/sanitizer-tools.sh"
require_sanitizer_tools clang clang++ cmake ctest

START=$(date +%s)
TESTS=(test_thread_safety test_live_grid test_arm_planning test_joint_angle_state_space test_arm_grid_checker)
# ctest names: every test of test_thread_safety, the 8-thread tests of the others, and the
# live grid's checker and planner threads beside a stream of updates.
REGEX='^ThreadSafety\.|\.EightThreads|^LiveGrid\.ThreadsBeside'

echo "check-tsan: configuring $BUILD (clang, DMG_SANITIZE_THREAD=ON)"
cmake -S "$ROOT" -B "$BUILD" "${GENERATOR[@]}" "${LAUNCHER[@]}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DDMG_SANITIZE_THREAD=ON -DDMG_BUILD_TESTS=ON -DDMG_BUILD_BENCH=OFF -DDMG_BUILD_DEMOS=OFF \
  >"$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log" >&2; die "configure failed (log above)"; }
echo "check-tsan: building ${TESTS[*]}"
cmake --build "$BUILD" -j "$JOBS" --target "${TESTS[@]}" >"$BUILD/tsan-build.log" 2>&1 ||
  { tail -40 "$BUILD/tsan-build.log" >&2; die "build failed (tail of $BUILD/tsan-build.log above)"; }
BUILT=$(date +%s)

# halt_on_error: the first race fails its test, with both stacks in the log.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
LOG=$BUILD/tsan-tests.log
status=0
# Tests run one at a time: each already uses 8 threads, and TSan's slowdown is per core.
ctest --test-dir "$BUILD" -R "$REGEX" -j 1 --timeout 1800 --output-on-failure -V >"$LOG" 2>&1 || status=$?
END=$(date +%s)

printf '\n%-62s %8s  %s\n' "test (8 threads, ThreadSanitizer)" "seconds" "result"
printf '%-62s %8s  %s\n' "---------------------------------" "-------" "------"
ran=0
while read -r line; do
  name=$(sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: ([^ ]+) .*/\1/' <<<"$line")
  secs=$(grep -oE '[0-9.]+ sec' <<<"$line" | cut -d' ' -f1)
  result=$(grep -oE 'Passed|\*\*\*Failed|Failed|\*\*\*Timeout|Not Run|Exception: [A-Za-z]+' <<<"$line" | head -1)
  printf '%-62s %8s  %s\n' "$name" "$secs" "${result#\*\*\*}"
  ran=$((ran + 1))
done < <(grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+:' "$LOG")
reports=$(grep -c 'WARNING: ThreadSanitizer' "$LOG" || true)
echo
echo "ThreadSanitizer reports: $reports (log: $LOG)"
echo "wall time: build $((BUILT - START)) s, tests $((END - BUILT)) s, total $((END - START)) s"
[ "$ran" -gt 0 ] || die "ctest ran no test matching '$REGEX' (see $LOG)"
if [ "$status" -ne 0 ] || [ "$reports" -ne 0 ]; then
  echo "check-tsan: FAILED (ctest exit $status, $reports ThreadSanitizer report(s))" >&2
  exit 1
fi
echo "check-tsan: $ran tests passed with no ThreadSanitizer report"
