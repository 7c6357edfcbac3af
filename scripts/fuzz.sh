#!/usr/bin/env bash
# Fuzzes every parser of outside data (tests/fuzz/fuzz_targets.h) with
# libFuzzer: builds the fuzz_<name> executables with Debian's clang and
# -fsanitize=fuzzer,address,undefined (-DFWSLAM_FUZZ=ON) in their own build
# folder, then runs each for SECONDS (default 60), one after the other.
#
# Each target starts from its committed seeds (tests/fuzz/corpus/<name>, read
# only) and the inputs earlier runs found (<build>/corpus/<name>, where new
# ones go). An input that crashes, hangs (-timeout), allocates more than
# -malloc_limit_mb at once, trips a sanitizer or breaks the contract is saved
# in <build>/findings/<name>/ and the target counts as failed: fix the parser,
# then copy the input to tests/fuzz/corpus/<name>/regression_<what> so that
# test_fuzz_corpus replays it in every build.
#
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (default: every target)
# Environment: FWSLAM_FUZZ_BUILD_DIR (default <source>/build-fuzz);
#   FWSLAM_FUZZ_JOBS (default 2) for the build and the number of targets run
#   at once; FWSLAM_FUZZ_NO_BUILD=1 runs what is built.
# Prints one line per target (executions, corpus size, findings); exit status
# 0 only if no target found anything.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
(($#)) && shift
build="${FWSLAM_FUZZ_BUILD_DIR:-$root/build-fuzz}"
jobs="${FWSLAM_FUZZ_JOBS:-2}"
# No single input of a fuzz run is larger than this, so no parser has a
# reason to allocate more than the limit below at once.
max_len=65536
malloc_limit_mb=256
timeout_s=10

if [[ "${FWSLAM_FUZZ_NO_BUILD:-0}" != 1 ]]; then
  "$root/scripts/install_packages.sh" clang libfuzzer-14-dev
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  echo "== fuzz: configuring $build (clang, FWSLAM_FUZZ=ON, address,undefined)"
  CXX=clang++ CC=clang cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFWSLAM_FUZZ=ON \
    -DFWSLAM_SANITIZE=address,undefined "${launcher[@]}" >/dev/null || { echo "fuzz: configure failed"; exit 1; }
  echo "== fuzz: building the fuzz targets (-j$jobs)"
  cmake --build "$build" -j"$jobs" --target fuzz_all || { echo "fuzz: build failed"; exit 1; }
fi

targets=("$@")
if ((${#targets[@]} == 0)); then
  for binary in "$build"/bin/fuzz_*; do
    name="$(basename "$binary")"
    [[ "$name" == fuzz_make_seeds ]] || targets+=("${name#fuzz_}")
  done
fi

# run_target NAME: one libFuzzer run; its log in <build>/fuzz_logs/NAME.log.
run_target() {
  local name="$1" corpus="$build/corpus/$1" findings="$build/findings/$1" log="$build/fuzz_logs/$1.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0" \
  UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$root/tests/sanitizers/ubsan.supp" \
  LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0" \
    "$build/bin/fuzz_$name" "$corpus" "$root/tests/fuzz/corpus/$name" -max_total_time="$seconds" \
      -timeout="$timeout_s" -malloc_limit_mb="$malloc_limit_mb" -rss_limit_mb=2048 -max_len="$max_len" \
      -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1
  echo "$?" >"$log.status"
}

# summarize NAME: "NAME: N execs (R/s), corpus C files, F findings".
summarize() {
  local name="$1" log="$build/fuzz_logs/$1.log" findings execs rate corpus exit_status
  findings="$(find "$build/findings/$name" -type f | wc -l)"
  execs="$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n 1)"
  rate="$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n 1)"
  corpus="$(find "$build/corpus/$name" -type f | wc -l)"
  # A run that failed without saving an input (it could not start, or died
  # outside an input) is a finding too.
  exit_status="$(cat "$log.status" 2>/dev/null || echo missing)"
  [[ "$exit_status" == 0 || "$findings" != 0 ]] || findings="1 (exit status $exit_status, no input saved)"
  printf '%-16s %10s execs (%s/s), %5s corpus files, %s findings%s\n' "$name" "${execs:-?}" "${rate:-?}" "$corpus" \
    "$findings" "$( [[ "$findings" != 0 ]] && echo " in $build/findings/$name/ (log $log)")"
  [[ "$findings" == 0 ]]
}

echo "== fuzz: ${#targets[@]} targets, ${seconds} s each, $jobs at a time"
running=0
for name in "${targets[@]}"; do
  [[ -x "$build/bin/fuzz_$name" ]] || { echo "fuzz: no target fuzz_$name in $build/bin"; exit 2; }
  run_target "$name" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n
    running=$((running - 1))
  fi
done
wait

echo "== fuzz summary"
status=0
for name in "${targets[@]}"; do summarize "$name" || status=1; done
exit "$status"
