#!/usr/bin/env bash
# Builds the project under the sanitizers (the FWSLAM_SANITIZE CMake option)
# and runs the CTest suite there, then prints one summary line per build.
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/, the
#         whole suite; UB aborts the test (-fno-sanitize-recover=undefined).
#   tsan: ThreadSanitizer in build-tsan/, the threaded tests only (end-to-end
#         SLAM and the concurrency tests). OpenCV runs its parallel loops
#         serially there (FWSLAM_TEST_OPENCV_THREADS=0, tests/testing/
#         test_main.cc): its oneTBB back-end is not instrumented, so TSan
#         would report every parallel_for_ hand-off; what is left to
#         suppress is in tests/sanitizers/tsan.supp.
# Usage: scripts/run_sanitizers.sh [asan|tsan|all] [extra ctest arguments...]
# Environment: FWSLAM_SANITIZE_JOBS (default 2) for the build and ctest -j;
#   FWSLAM_SANITIZE_BUILD_PREFIX (default <source>/build-) names the build
#   directories <prefix>asan and <prefix>tsan, e.g. /tmp/b_ for /tmp/b_asan.
# Exit status 0 only if every build passed all its tests with no report.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
which="${1:-all}"
(($#)) && shift
jobs="${FWSLAM_SANITIZE_JOBS:-2}"
prefix="${FWSLAM_SANITIZE_BUILD_PREFIX:-$root/build-}"

# The tests TSan runs and the targets they need, so the TSan build compiles
# only those. Every thread our code starts is exercised here: LocalMapping and
# LoopClosing threads (System life cycle, threaded end-to-end runs with and
# without relocalization; the PreprocessingStage thread in every System run),
# the two-view std::async, BlockingQueue, the Map / KeyFrameDatabase
# concurrency tests, PreprocessingStage alone (test_preprocess_enhance),
# OneAheadStage alone (test_core), both pipeline stages on a real sequence
# (test_slam_deterministic's pipelined run), mono_fw's SequencePrefetcher
# (test_io) and a map merge in the loop thread while Tracking and
# LocalMapping run (test_slam_map_merging's threaded case). test_slam_jitter starts no thread of ours and is left to the ASan
# build.
tsan_tests='^(test_core|test_io|test_preprocess_enhance|test_map_concurrency|test_place_recognition_concurrency|test_slam_system|test_slam_deterministic|test_slam_straight_clean|test_slam_relocalization|test_slam_loop_closing_ThreadedRunKeepsOneConsistentMap|test_slam_map_merging_ThreadedRunMergesTheMapsAcrossTheGap)$'
tsan_targets=(fw_synth test_core test_io test_preprocess_enhance test_map_concurrency test_place_recognition_concurrency
              test_slam_system test_slam_deterministic test_slam_straight_clean test_slam_relocalization test_slam_loop_closing
              test_slam_map_merging)

# Runtime options. Every process (a test or a tool a test starts) writes its
# reports to <build>/sanitizer_reports/<tool>.<pid> (log_path, set per build),
# so a report counts even where a test expects its child to fail.
supp="$root/tests/sanitizers"
# UB aborts the test that hit it (also compiled -fno-sanitize-recover).
ubsan_options="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
# detect_leaks stays on: a leak in our code is a finding too.
asan_options="detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
lsan_options="suppressions=$supp/lsan.supp:print_suppressions=0"
# history_size=7 (the most) keeps both stacks of a report restorable.
tsan_options="suppressions=$supp/tsan.supp:second_deadlock_stack=1:history_size=7"

# count PATTERN DIR: number of lines matching PATTERN in the report files.
count() { cat "$2"/* 2>/dev/null | grep -c "$1"; }

# run_one NAME SANITIZERS CTEST_REGEX TARGETS [ctest args...]: configure,
# build TARGETS (a space-separated list; empty: everything), test, summarize.
run_one() {
  local name="$1" sanitizers="$2" regex="$3" targets="$4"
  shift 4
  local build="$prefix$name"
  local opencv_threads=""  # OpenCV's default: its thread pool
  local serial_env=()
  # Under TSan the thread pools of uninstrumented libraries run serially:
  # OpenCV's oneTBB back-end and CHOLMOD's OpenMP team (libgomp), whose
  # barriers TSan cannot see (the loop thread's pose graph reported one).
  [[ "$sanitizers" == thread ]] && opencv_threads=0 && serial_env=(OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1)
  local log="$build/sanitizer_ctest.log" reports="$build/sanitizer_reports"
  echo "== $name: configuring $build (FWSLAM_SANITIZE=$sanitizers)"
  if ! cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
       -DFWSLAM_SANITIZE="$sanitizers" >/dev/null; then
    summary+=("$name ($sanitizers): configure FAILED")
    return
  fi
  echo "== $name: building (-j$jobs)"
  local target_args=()
  [[ -n "$targets" ]] && target_args=(--target $targets)
  if ! cmake --build "$build" -j"$jobs" "${target_args[@]}"; then
    summary+=("$name ($sanitizers): build FAILED")
    return
  fi
  local select=()
  [[ -n "$regex" ]] && select=(-R "$regex")
  rm -rf "$reports" && mkdir -p "$reports"
  echo "== $name: running ctest ${select[*]} $*"
  (cd "$build" &&
   ASAN_OPTIONS="$asan_options:log_path=$reports/asan" \
   LSAN_OPTIONS="$lsan_options" \
   UBSAN_OPTIONS="$ubsan_options:log_path=$reports/ubsan" \
   TSAN_OPTIONS="$tsan_options:log_path=$reports/tsan" \
   FWSLAM_TEST_OPENCV_THREADS="$opencv_threads" \
   env "${serial_env[@]}" ctest --output-on-failure -j"$jobs" "${select[@]}" "$@") 2>&1 | tee "$log"
  local failed total
  read -r failed total < <(sed -nE 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1 \2/p' "$log" | tail -n 1)
  local asan lsan ubsan tsan
  asan="$(count 'ERROR: AddressSanitizer' "$reports")"
  lsan="$(count 'ERROR: LeakSanitizer' "$reports")"
  ubsan="$(count 'runtime error:' "$reports")"
  tsan="$(count 'WARNING: ThreadSanitizer' "$reports")"
  local file
  for file in "$reports"/*; do
    [[ -e "$file" ]] && echo "== $name report $file: $(grep -m1 '^SUMMARY:' "$file")"
  done
  local findings
  case "$name" in
    asan) findings="asan=$asan lsan=$lsan ubsan=$ubsan" ;;
    *) findings="tsan=$tsan" ;;
  esac
  local line="$name ($sanitizers): $((${total:-0} - ${failed:-0}))/${total:-0} tests passed | findings: $findings | reports $reports"
  summary+=("$line")
  [[ -n "$total" && "$failed" == 0 && $((asan + lsan + ubsan + tsan)) == 0 ]] || status=1
}

# reuse_sequences: ctest arguments for the tsan run. fw_synth starts no thread
# of ours and renders a sequence in well over 5 minutes under TSan, so the tsan
# run takes the sequences the asan run rendered (same source and seeds) and
# skips those fixtures' setup (-FS); sequences asan did not render (tsan run
# alone, or a render that failed) are rendered under TSan as usual.
tsan_sequences=(straight_clean straight_flap8 circle_gap_jitter)
reuse_sequences() {
  local asan_log="${prefix}asan/sanitizer_ctest.log" reused=() seq
  for seq in "${tsan_sequences[@]}"; do
    if [[ -f "$asan_log" ]] && grep -Eq "render_$seq \.+ +Passed" "$asan_log"; then
      mkdir -p "${prefix}tsan/test_data"
      rm -rf "${prefix}tsan/test_data/$seq"
      cp -r "${prefix}asan/test_data/$seq" "${prefix}tsan/test_data/$seq"
      reused+=("$seq")
    fi
  done
  ((${#reused[@]})) && echo "-FS ^seq_($(IFS='|'; echo "${reused[*]}"))\$"
}

status=0
summary=()
case "$which" in
  asan) run_one asan address,undefined "" "" "$@" ;;
  tsan) run_one tsan thread "$tsan_tests" "${tsan_targets[*]}" $(reuse_sequences) "$@" ;;
  all)
    run_one asan address,undefined "" "" "$@"
    run_one tsan thread "$tsan_tests" "${tsan_targets[*]}" $(reuse_sequences) "$@"
    ;;
  *) echo "run_sanitizers.sh: unknown build '$which' (asan, tsan or all)" >&2; exit 2 ;;
esac

echo "== sanitizer summary"
printf '%s\n' "${summary[@]}"
exit "$status"
