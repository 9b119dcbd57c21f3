#!/usr/bin/env bash
# Hostile-input check: builds the library, the libFuzzer harnesses of fuzz/ and the reader
# tests with clang and -fsanitize=address,undefined (plus libFuzzer's coverage), fuzzes every
# reader for a bounded time, runs the reader and checker tests under the same sanitizers and
# prints one table. Exits non-zero when a harness leaves a finding (crash, leak, timeout or
# out-of-memory file) or a sanitizer test fails.
#
#   scripts/check-hostile.sh [--time SECONDS] [--runs N] [--input-timeout S] [--jobs J]
#                            [--only fuzz_a,fuzz_b] [--no-tests] [--build-dir DIR]
#
# --time (or DMG_FUZZ_TIME) is the fuzzing time per harness, default 45 s: with 2 harnesses
# at a time (--jobs / DMG_FUZZ_JOBS) the eleven harnesses take ~4.5 min, so the whole script stays
# under 15 min on 2 cores from a warm ccache. The build folder (default build-fuzz, or
# DMG_HOSTILE_BUILD_DIR) is reused, and so are the corpora grown in it (fuzz-corpus/), so a
# later run starts where the last one stopped. Findings of this run: fuzz-findings/<stamp>/.
# --runs N (or DMG_FUZZ_RUNS) is the long run: each harness goes on until it has executed N
# inputs, with --time as a ceiling (default then 4 h); readers differ 10x in speed, so a
# count, not a time, is what gives each the same depth. libFuzzer's per-input timeout is wall
# time: a run under `nice` beside other work starves and reports slow inputs as hangs, so
# give such a run --input-timeout (seconds, for every harness; 10-20 s by default).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
TIME=${DMG_FUZZ_TIME:-45}
JOBS=${DMG_FUZZ_JOBS:-2}
BUILD=${DMG_HOSTILE_BUILD_DIR:-$ROOT/build-fuzz}
RUNS=${DMG_FUZZ_RUNS:-0}
INPUT_TIMEOUT=${DMG_FUZZ_INPUT_TIMEOUT:-0}
TIME_GIVEN=${DMG_FUZZ_TIME:+1}
ONLY=""
RUN_TESTS=1

die() { echo "check-hostile: $*" >&2; exit 2; }

while [ $# -gt 0 ]; do
  case "$1" in
    --time) TIME=${2:?--time needs seconds}; TIME_GIVEN=1; shift 2 ;;
    --input-timeout) INPUT_TIMEOUT=${2:?--input-timeout needs seconds}; shift 2 ;;
    --runs) RUNS=${2:?--runs needs a count}; shift 2 ;;
    --jobs) JOBS=${2:?--jobs needs a count}; shift 2 ;;
    --only) ONLY=${2:?--only needs harness names}; shift 2 ;;
    --no-tests) RUN_TESTS=0; shift ;;
    --build-dir) BUILD=${2:?--build-dir needs a folder}; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$TIME" =~ ^[0-9]+$ && "$TIME" -ge 1 ]] || die "--time: expected whole seconds >= 1, got '$TIME'"
[[ "$JOBS" =~ ^[0-9]+$ && "$JOBS" -ge 1 ]] || die "--jobs: expected a count >= 1, got '$JOBS'"
[[ "$INPUT_TIMEOUT" =~ ^[0-9]+$ ]] || die "--input-timeout: expected whole seconds, got '$INPUT_TIMEOUT'"
[[ "$RUNS" =~ ^[0-9]+$ ]] || die "--runs: expected a count of inputs, got '$RUNS'"
# A long run by count gets a 4 h ceiling per harness unless --time says otherwise.
if [ "$RUNS" -gt 0 ] && [ -z "$TIME_GIVEN" ]; then TIME=14400; fi
# shellcheck source=sanitizer-tools.sh
source "$ROOT/scripts/sanitizer-tools.sh"
require_sanitizer_tools clang clang++ cmake

START=$(date +%s)

# ---- harnesses: name, reader, -max_len, -timeout (s), dictionary, files of maps/ as seeds,
# -rss_limit_mb ----
# -max_len keeps inputs near the size of real files of each kind (a 4 KiB grid header page
# plus small sections for .dmgc). The COLLADA timeout is longer: Assimp parses a whole XML
# document per input; so are the map harnesses': their seeds decode up to 5.8 M pixels twice
# per input (0.4 s in Release, several seconds under ASan). The map harnesses reach images
# of millions of pixels from a few KB (fuzz/image_seeds.hpp): an input that needs more than
# 2.5 GB there is a finding, the limit the map readers are meant to stay under; elsewhere
# 2 GB. Generated seeds (fuzz_make_seeds: COLLADA instance graphs, big-but-cheap images, ROS
# map YAMLs naming them) join the committed ones of fuzz/corpus/. fuzz_output_rule writes
# files by the output rule (src/core/detail/output_file.hpp) over folders, FIFOs, devices,
# symlinks, inputs and foreign files; its input is a script of 4-byte steps.
HARNESSES=(
  "fuzz_npy|npy (.npy)|4096|10|||2048"
  "fuzz_dmgc|grid file (.dmgc)|24576|10|||2048"
  "fuzz_dmgt|tail cache (.dmgt)|8192|10|||2048"
  "fuzz_ros_map|ROS map YAML|4096|30|yaml.dict||2560"
  "fuzz_map_image|map image (PGM/PPM/PNG)|8192|30|||2560"
  "fuzz_polygon_world|polygon world YAML|8192|10|yaml.dict|maps/worlds/bugtrap.yaml maps/worlds/maze.yaml|2048"
  "fuzz_robot|robot YAML|4096|10|yaml.dict|maps/robots/car.yaml maps/robots/lshape.yaml|2048"
  "fuzz_arm|arm YAML|4096|10|yaml.dict|maps/arms/vgt12.yaml maps/arms/revolute6.yaml|2048"
  "fuzz_problem|problem (.cfg)|4096|10|cfg.dict|maps/worlds/bugtrap.cfg maps/ompl-mazes/normal.cfg|2048"
  "fuzz_collada|COLLADA (.dae)|8192|20|collada.dict||2048"
  "fuzz_output_rule|output rule (writes)|64|10|||2048"
)
# The tests that read files or check validity, run under the same sanitizers. Excluded:
#  * consumer_find_package: it installs the tree and builds a separate project against it
#    with the system compiler and no sanitizer flags, and an ASan/UBSan/coverage-instrumented
#    libdmg cannot be linked into an uninstrumented executable (undefined __asan_*,
#    __ubsan_* and __sanitizer_cov_* symbols);
#  * test_hostile_inputs' command-line cases run `dmg` under `ulimit -v 8 GiB`, and ASan
#    reserves terabytes of shadow address space at start-up, so the instrumented CLI cannot
#    start under that limit. They run, and a failed test whose output is ASan's "failed to
#    allocate" at start-up is listed as not runnable under ASan instead of as a failure.
TESTS=(test_npy test_ros_map test_world test_problem test_cspace_file test_arm test_arm_ik
       test_hostile_inputs test_grid_validity_checker test_collada_instances
       test_output_rule_concurrency)
EXCLUDE='consumer_find_package'


selected=()
for h in "${HARNESSES[@]}"; do
  name=${h%%|*}
  if [ -z "$ONLY" ] || [[ ",$ONLY," == *",$name,"* ]]; then selected+=("$h"); fi
done
[ ${#selected[@]} -gt 0 ] || die "--only '$ONLY' names no harness (fuzz_npy, fuzz_dmgc, ...)"

# ---- build ---------------------------------------------------------------------------------
SAN="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
echo "check-hostile: configuring $BUILD (clang, $SAN)"
cmake -S "$ROOT" -B "$BUILD" "${GENERATOR[@]}" "${LAUNCHER[@]}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DCMAKE_CXX_FLAGS="$SAN" \
  -DDMG_BUILD_FUZZ=ON -DDMG_BUILD_TESTS=ON -DDMG_BUILD_BENCH=OFF -DDMG_BUILD_DEMOS=OFF \
  >"$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log" >&2; die "configure failed (log above)"; }
targets=(dmg_fuzzers)
[ "$RUN_TESTS" -eq 1 ] && targets+=("${TESTS[@]}")
echo "check-hostile: building ${targets[*]}"
cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}" >"$BUILD/hostile-build.log" 2>&1 ||
  { tail -40 "$BUILD/hostile-build.log" >&2; die "build failed (tail of $BUILD/hostile-build.log above)"; }
BUILT=$(date +%s)

# ---- sanitizer settings shared by harnesses and tests ----------------------------------------
# Assimp leaks ~1 KB per failed import inside its own library; fuzz/lsan.supp suppresses
# leaks whose stack is in libassimp only, so our leaks still count.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$ROOT/fuzz/lsan.supp:print_suppressions=0"

# Every input is written to a file before the reader sees it: on tmpfs that costs about a
# third of what it costs on disk (measured 2.7k -> 7.5k executions/s for .npy).
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi

# ---- seeds -----------------------------------------------------------------------------------
SEEDS=$BUILD/fuzz-seeds
rm -rf "$SEEDS"
"$BUILD/fuzz/fuzz_make_seeds" "$SEEDS" || die "fuzz_make_seeds failed to write the binary seeds"

STAMP=$(date +%Y%m%d-%H%M%S)
FINDINGS=$BUILD/fuzz-findings/$STAMP
mkdir -p "$FINDINGS" "$BUILD/fuzz-corpus"

# One harness for TIME seconds. libFuzzer stops at its first finding, so a known defect
# found early would end the run: the harness is restarted on the grown corpus until the
# budget is spent (at most 25 rounds), and the executions of all rounds are summed from
# libFuzzer's final stats. (Fork mode would keep going by itself, but its parent counts a
# job's executions only when the job ends, which undercounts short runs badly.) The outer
# `timeout` is a hard stop should libFuzzer itself hang.
run_harness() {
  local spec=$1 name reader maxlen timeout dict maps rss
  IFS='|' read -r name reader maxlen timeout dict maps rss <<<"$spec"
  [ "$INPUT_TIMEOUT" -gt 0 ] && timeout=$INPUT_TIMEOUT
  local corpus=$BUILD/fuzz-corpus/$name out=$FINDINGS/$name seeds=()
  mkdir -p "$corpus" "$out"
  [ -d "$ROOT/fuzz/corpus/${name#fuzz_}" ] && seeds+=("$ROOT/fuzz/corpus/${name#fuzz_}")
  [ -d "$SEEDS/${name#fuzz_}" ] && seeds+=("$SEEDS/${name#fuzz_}")
  if [ -n "$maps" ]; then
    mkdir -p "$SEEDS/maps-$name"
    for f in $maps; do cp "$ROOT/$f" "$SEEDS/maps-$name/"; done
    seeds+=("$SEEDS/maps-$name")
  fi
  local args=(-timeout="$timeout" -rss_limit_mb="$rss" -malloc_limit_mb="$rss" -max_len="$maxlen"
              -artifact_prefix="$out/" -print_final_stats=1 -print_funcs=0)
  [ -n "$dict" ] && args+=(-dict="$ROOT/fuzz/dict/$dict")
  local deadline=$(( $(date +%s) + TIME )) round=0 total=0 left n log
  local runs=()
  while [ "$round" -lt 25 ]; do
    left=$(( deadline - $(date +%s) ))
    [ "$left" -ge 1 ] || break
    if [ "$RUNS" -gt 0 ]; then
      [ "$total" -lt "$RUNS" ] || break
      runs=(-runs=$((RUNS - total)))
    fi
    round=$((round + 1))
    log=$out/fuzz-$round.log
    (cd "$out" && timeout --kill-after=30 $((left + 300)) "$BUILD/fuzz/$name" "${args[@]}" \
       "${runs[@]}" -max_total_time="$left" "$corpus" "${seeds[@]}" </dev/null >"$log" 2>&1) || true
    n=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+$' || true)
    if [ -z "$n" ]; then  # no final stats: libFuzzer itself failed; say so in the table
      echo "round $round ended without final stats (see $log)" >"$out/broken"
      break
    fi
    total=$((total + n))
    grep -qE '^Done [0-9]+ runs in' "$log" && break  # the budget is spent without a finding
  done
  echo "$total" >"$out/executions"
  echo "$round" >"$out/rounds"
}
export -f run_harness
export BUILD ROOT SEEDS FINDINGS TIME RUNS INPUT_TIMEOUT

if [ "$RUNS" -gt 0 ]; then
  echo "check-hostile: fuzzing ${#selected[@]} readers, $RUNS inputs each (at most ${TIME} s), $JOBS at a time"
else
  echo "check-hostile: fuzzing ${#selected[@]} readers, ${TIME} s each, $JOBS at a time"
fi
printf '%s\n' "${selected[@]}" | xargs -d '\n' -P "$JOBS" -I{} bash -c 'run_harness "$1"' _ {}
FUZZED=$(date +%s)

# ---- tests under the sanitizers ----------------------------------------------------------------
tests_status="skipped"
tests_failed=0
if [ "$RUN_TESTS" -eq 1 ]; then
  # gtest_discover_tests names tests Suite.Name: select them by the suites of the chosen
  # executables.
  suites=()
  for t in "${TESTS[@]}"; do
    while read -r s; do suites+=("${s%.}"); done < <("$BUILD/tests/$t" --gtest_list_tests | grep -E '^[A-Za-z_0-9/]+\.$')
  done
  regex="^($(IFS='|'; echo "${suites[*]}"))\\."
  echo "check-hostile: running ${#suites[@]} suites of ${TESTS[*]} under the sanitizers"
  log=$BUILD/hostile-tests.log
  ctest --test-dir "$BUILD" -R "$regex" -E "$EXCLUDE" -j "$JOBS" --timeout 900 \
    --output-on-failure >"$log" 2>&1 || true
  failed=$(grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+: .*(\*\*\*Failed|\*\*\*Exception|\*\*\*Timeout|Not Run)' "$log" |
           sed -E 's/.*Test +#[0-9]+: ([^ ]+) .*/\1/' | sort -u || true)
  # Tests whose only trouble is an instrumented `dmg` that cannot start under `ulimit -v`.
  unrunnable=$(awk '/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: /{name=$0; sub(/.*Test +#[0-9]+: /, "", name); sub(/ .*/, "", name)}
                    /AddressSanitizer failed to allocate/ && name != "" {print name}' "$log" | sort -u || true)
  real=$(comm -23 <(echo "$failed" | sed '/^$/d') <(echo "$unrunnable" | sed '/^$/d'))
  if [ -z "$(grep -E 'tests passed' "$log" || true)" ]; then
    tests_failed=1
    tests_status="FAILED: ctest did not run (see $log)"
  elif [ -n "$real" ]; then
    tests_failed=1
    tests_status="FAILED ($(echo "$real" | tr '\n' ' ')see $log)"
  else
    tests_status="passed"
  fi
  [ -n "$unrunnable" ] && tests_status="$tests_status; not runnable under ASan (CLI under ulimit -v): $(echo "$unrunnable" | sed '/^$/d' | wc -l) ($(echo "$unrunnable" | tr '\n' ' ' | sed 's/ $//'))"
  tests_summary=$(grep -E 'tests passed|tests failed' "$log" | tail -1 || true)
  [ -n "$tests_summary" ] && tests_status="$tests_status: $tests_summary"
fi
END=$(date +%s)

# ---- table -----------------------------------------------------------------------------------
# Where a finding stops, from re-running the harness on it: a broken promise's message, a
# UBSan report's location, or else the first stack frame in our sources.
signature() {
  local harness=$1 file=$2 rss=$3 log sig
  # Stack paths read $BUILD/../src/...: normalise them to the repository's.
  log=$(timeout 120 "$BUILD/fuzz/$harness" -timeout=25 -rss_limit_mb="$rss" -malloc_limit_mb="$rss" "$file" </dev/null 2>&1 |
        sed "s|$BUILD/\\.\\./|$ROOT/|g" || true)
  sig=$(grep -oE 'breaks a promise: .*' <<<"$log" | head -1 || true)
  [ -z "$sig" ] && sig=$(grep -oE '[^ ]*/(src|fuzz|planners)/[^ ]*: runtime error: .{0,60}' <<<"$log" | head -1 | sed "s|$ROOT/||" || true)
  [ -z "$sig" ] && sig=$(grep -E '^ *#[0-9]+ .* in .*'"$ROOT"'/(src|fuzz|planners)/' <<<"$log" |
                        grep -v 'LLVMFuzzerTestOneInput\|fuzz_support' | head -1 |
                        sed -E 's/^ *#[0-9]+ 0x[0-9a-f]+ in //; s|'"$ROOT"'/||' || true)
  [ -z "$sig" ] && sig=$(grep -oE 'ERROR: [A-Za-z]+: [A-Za-z-]+( on unknown address [0-9a-fx]+)?|out-of-memory \(malloc\([0-9]+\)\)|ALARM: working on the last Unit for [0-9]+ seconds' <<<"$log" | head -1 || true)
  echo "${sig:-no report on re-run (flaky or state-dependent)}"
}

findings_total=0
printf '\n%-26s %-20s %12s  %s\n' "reader" "harness" "executions" "findings"
printf '%-26s %-20s %12s  %s\n' "------" "-------" "----------" "--------"
for spec in "${selected[@]}"; do
  IFS='|' read -r name reader _ _ _ _ rss <<<"$spec"
  out=$FINDINGS/$name
  execs=$(cat "$out/executions" 2>/dev/null || echo "?")
  files=()
  while IFS= read -r -d '' f; do files+=("$f"); done < <(find "$out" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) -print0 | sort -z)
  if [ ${#files[@]} -eq 0 ]; then
    summary="0"
  else
    findings_total=$((findings_total + ${#files[@]}))
    kinds=$(for f in "${files[@]}"; do basename "$f" | cut -d- -f1; done | sort | uniq -c | awk '{printf "%s%s %s", sep, $1, $2; sep=", "}')
    summary="${#files[@]} ($kinds) in ${out#"$ROOT"/}"
  fi
  if [ -f "$out/broken" ]; then
    summary="$summary; HARNESS BROKEN: $(cat "$out/broken")"
    findings_total=$((findings_total + 1))
  fi
  printf '%-26s %-20s %12s  %s\n' "$reader" "$name" "$execs" "$summary"
  # Up to three distinct stop points per harness, so a known defect is recognised at a glance.
  if [ ${#files[@]} -gt 0 ]; then
    for f in "${files[@]:0:8}"; do echo "$(basename "$f" | cut -d- -f1): $(signature "$name" "$f" "$rss")"; done |
      sort | uniq -c | head -3 | sed 's/^/    /'
  fi
done
echo
echo "sanitizer tests: $tests_status"
echo "wall time: build $((BUILT - START)) s, fuzzing $((FUZZED - BUILT)) s, tests $((END - FUZZED)) s, total $((END - START)) s"
if [ "$findings_total" -gt 0 ] || [ "$tests_failed" -ne 0 ]; then
  echo "check-hostile: FAILED: $findings_total finding file(s), tests $tests_status" >&2
  exit 1
fi
echo "check-hostile: no findings; sanitizer tests $tests_status"
