#!/usr/bin/env bash
# Builds the project under the sanitizers (the FWSLAM_SANITIZE CMake option)
# and runs the CTest suite there, then prints one summary line per build.
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/, the
#         whole suite.
#   tsan: ThreadSanitizer in build-tsan/, the threaded tests only (end-to-end
#         SLAM and the concurrency tests); OpenCV, TBB and Ceres are not
#         instrumented, see tests/sanitizers/tsan.supp.
# Usage: scripts/run_sanitizers.sh [asan|tsan|all] [extra ctest arguments...]
# Environment: FWSLAM_SANITIZE_JOBS (default 2) for the build and ctest -j.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
which="${1:-all}"
(($#)) && shift
jobs="${FWSLAM_SANITIZE_JOBS:-2}"

# The tests TSan runs (every thread our code starts is exercised by these) and
# the targets they need, so the TSan build compiles only those.
tsan_tests='^(test_slam_|test_map_concurrency$|test_place_recognition_concurrency$)'
tsan_targets=(fw_synth test_slam_system test_slam_straight_clean test_slam_jitter
              test_slam_deterministic test_map_concurrency test_place_recognition_concurrency)

summary=()

# run_one NAME SANITIZERS CTEST_REGEX TARGETS [ctest args...]: configure,
# build TARGETS (a space-separated list; empty: everything), test, summarize.
run_one() {
  local name="$1" sanitizers="$2" regex="$3" targets="$4"
  shift 4
  local build="$root/build-$name"
  local log="$build/sanitizer_ctest.log"
  echo "== $name: configuring $build (FWSLAM_SANITIZE=$sanitizers)"
  if ! cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
       -DFWSLAM_SANITIZE="$sanitizers" >/dev/null; then
    summary+=("$name: configure FAILED")
    return
  fi
  echo "== $name: building (-j$jobs)"
  local target_args=()
  [[ -n "$targets" ]] && target_args=(--target $targets)
  if ! cmake --build "$build" -j"$jobs" "${target_args[@]}"; then
    summary+=("$name: build FAILED")
    return
  fi
  local select=()
  [[ -n "$regex" ]] && select=(-R "$regex")
  echo "== $name: running ctest ${select[*]} $*"
  (cd "$build" && ctest --output-on-failure -j"$jobs" "${select[@]}" "$@") \
    2>&1 | tee "$log"
  local result
  result="$(grep -E 'tests passed|tests failed' "$log" | tail -n 1)"
  # Sanitizer reports, counted from the output of the tests that failed
  # (ctest prints a passing test's output only with -V).
  local asan ubsan tsan leaks
  asan="$(grep -c 'ERROR: AddressSanitizer' "$log")"
  ubsan="$(grep -c 'runtime error:' "$log")"
  tsan="$(grep -c 'WARNING: ThreadSanitizer' "$log")"
  leaks="$(grep -c 'ERROR: LeakSanitizer' "$log")"
  summary+=("$name: ${result:-no ctest result} | reports: asan=$asan ubsan=$ubsan lsan=$leaks tsan=$tsan | log $log")
}

# UBSan findings fail the test that hit them, with a stack to read.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# detect_leaks stays on: a leak in our code is a finding too.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export TSAN_OPTIONS="suppressions=$root/tests/sanitizers/tsan.supp:second_deadlock_stack=1:history_size=4"

case "$which" in
  asan) run_one asan address,undefined "" "" "$@" ;;
  tsan) run_one tsan thread "$tsan_tests" "${tsan_targets[*]}" "$@" ;;
  all)
    run_one asan address,undefined "" "" "$@"
    run_one tsan thread "$tsan_tests" "${tsan_targets[*]}" "$@"
    ;;
  *) echo "run_sanitizers.sh: unknown build '$which' (asan, tsan or all)" >&2; exit 2 ;;
esac

echo "== sanitizer summary"
status=0
for line in "${summary[@]}"; do
  echo "$line"
  [[ "$line" == *"100% tests passed"* && "$line" == *"asan=0 ubsan=0 lsan=0 tsan=0"* ]] || status=1
done
exit "$status"
