#!/usr/bin/env bash
# The SLAM speed benchmark of issue 3, in one command: per-frame tracking time
# by stage, CPU per frame by thread, local mapping per keyframe, and whether
# the system keeps up with a 30 FPS camera, at 1920x1080 / 2000 features and
# 640x480 / 1000 features, on rendered straight flights (fw_synth, seed 3,
# flapping jitter, vibration and blur; rendered once into OUT/sequences).
#
#   bash scripts/benchmark_slam.sh [--runs N] [--seconds S] [--out DIR]
#
# Runs fw_bench_slam (frames decoded before the run) per size: once unpaced
# (frames handed as fast as taken), N times at the camera's pace (--realtime,
# which sets System.liveCamera: keyframes shed while the frames fall behind)
# with System.backgroundThreadNice 0 (the default) and N times with 19 (the
# mapper yields all the time; 1080p only), scores each trajectory against groundtruth.txt, and prints a
# table of medians and ranges (writes OUT/summary.json). Before the runs it
# times ORB extraction on one thread pinned to each core: on a shared virtual
# machine a core can run 1.5x slower than its neighbour for a while, which
# moves every figure below.
#   --runs N     paced runs per case (default 3)
#   --seconds S  the 1080p flight's duration (default 20; 640x480: 10 s)
#   --out DIR    where sequences and runs stay (default build/benchmark_slam)
# ~8 min with the defaults on 2 idle cores (rendering ~2 min the first time).
# Builds fw_synth, fw_bench_slam and fw_bench_features in
# ${FWSLAM_BUILD_DIR:-build} if needed. Python: /usr/bin/python3.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FWSLAM_BUILD_DIR:-$root/build}"
bin="$build/bin"
python=/usr/bin/python3
usage="usage: scripts/benchmark_slam.sh [--runs N] [--seconds S] [--out DIR]"

runs=3
seconds=20
out="$build/benchmark_slam"
while (($#)); do
  case "$1" in
    --runs) runs="${2:?--runs needs a value}"; shift ;;
    --seconds) seconds="${2:?--seconds needs a value}"; shift ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    -h|--help) echo "$usage"; exit 0 ;;
    *) echo "benchmark_slam.sh: unknown argument '$1'; $usage" >&2; exit 2 ;;
  esac
  shift
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "benchmark_slam.sh: --runs needs a positive integer, got '$runs'" >&2; exit 2; }
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "benchmark_slam.sh: --seconds needs a positive integer, got '$seconds'" >&2; exit 2; }

if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build "$build" --target fw_synth fw_bench_slam fw_bench_features -j2 > /dev/null
mkdir -p "$out/sequences" "$out/runs"
out="$(cd "$out" && pwd)"

# render NAME WIDTH HEIGHT SECONDS: the flight, unless a complete one is there.
render() {
  local dir="$out/sequences/$1"
  if [[ -f "$dir/meta.json" && "$(grep -c . "$dir/times.txt" 2>/dev/null)" == "$(($4 * 30))" ]]; then return; fi
  rm -rf "$dir"
  echo "rendering $1 (${2}x$3, $4 s) ..."
  "$bin/fw_synth" --preset straight --width "$2" --height "$3" --seconds "$4" --seed 3 --out "$dir" > /dev/null
}
render "straight_1920x1080_${seconds}s" 1920 1080 "$seconds"
render straight_640x480_10s 640 480 10

# Extraction time per core (one thread, pinned), the machine's state today.
cores="$out/runs/cores.txt"
: > "$cores"
if command -v taskset > /dev/null; then
  for cpu in $(seq 0 $(($(nproc) - 1))); do
    line="$(taskset -c "$cpu" "$bin/fw_bench_features" --repetitions 20 --threads 1 \
      --image "$out/sequences/straight_1920x1080_${seconds}s/images/000000.png" | head -1)"
    echo "$cpu $line" >> "$cores"
  done
fi

# run CASE SEQUENCE FEATURES [fw_bench_slam flags]: OUT/runs/CASE.{json,log,txt} and
# ate_CASE.json. A failed run is reported and left out of the table (its log
# stays); the others go on.
failed=0
run() {
  local case_name="$1" sequence="$out/sequences/$2" features="$3" status=0
  shift 3
  echo "running $case_name ..."
  "$bin/fw_bench_slam" "$sequence" --features "$features" "$@" --json "$out/runs/$case_name.json" \
    --trajectory "$out/runs/$case_name.txt" > "$out/runs/$case_name.log" 2>&1 || status=$?
  if ((status != 0)); then
    echo "benchmark_slam.sh: $case_name failed (exit status $status), see $out/runs/$case_name.log" >&2
    rm -f "$out/runs/$case_name.json"
    failed=1
    return
  fi
  "$python" "$root/scripts/evaluate_ate.py" --est "$out/runs/$case_name.txt" --gt "$sequence/groundtruth.txt" \
    --json "$out/runs/ate_$case_name.json" > /dev/null 2> "$out/runs/ate_$case_name.log" ||
    echo "benchmark_slam.sh: $case_name not scored: $(head -1 "$out/runs/ate_$case_name.log")" >&2
}
rm -f "$out"/runs/*.json
run 1080_unpaced "straight_1920x1080_${seconds}s" 2000
for k in $(seq 1 "$runs"); do
  run "1080_realtime_nice0_$k" "straight_1920x1080_${seconds}s" 2000 --realtime
  run "1080_realtime_nice19_$k" "straight_1920x1080_${seconds}s" 2000 --realtime --background-nice 19
done
run 480_unpaced straight_640x480_10s 1000
run 480_realtime_nice0_1 straight_640x480_10s 1000 --realtime

"$python" "$root/scripts/fwslam_eval/speed_summary.py" --runs "$out/runs" --cores "$cores" \
  --json "$out/summary.json"
echo "runs: $out/runs, summary: $out/summary.json"
exit "$failed"
