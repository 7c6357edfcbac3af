#!/usr/bin/env bash
# Benchmark tables of FW-ORB-SLAM on rendered flights.
#
# Paper mode (default): renders four jittered flights with outdoor illumination
# changes shaped like the paper's FW-01..04 (straight, slight turn, sharp turn,
# circle; fw_synth presets), runs the stabilizer alone (Table III: mean
# inter-frame PSNR raw vs stabilized) and the SLAM system three times per
# flight (no preprocessing / stabilizer only / stabilizer + enhancer), scores
# each trajectory against groundtruth.txt and gps.csv (Sim(3) alignment), and
# prints Table III, Table IV (ATE and tracked fraction, 'x' below 50 % tracked)
# and Table VI (tracking FPS from the run's own timers, and wall FPS).
#   default: 640x360, --seconds (15 s) per flight, ~20 min on 2 idle cores;
#   --full:  1920x1080, the paper's Table II durations, 2000 features
#            (ORBextractor keys of config/fw_1920x1080.yaml).
#
# --orbslam3-bar: the comparison with ORB-SLAM3's published run on this
# machine (issue 3): 1280x720, 2000 features, 17.8 s flights: a clean
# 163 m straight line and a clean 461 m circle, and the same two with
# flapping jitter, vibration and blur. Prints tracked %, maps and
# initializations, ATE vs groundtruth.txt, median tracking ms/frame and the
# processing time against the flight's duration, beside ORB-SLAM3's figures.
#
# Usage: scripts/run_benchmark.sh [--full | --orbslam3-bar] [--out DIR]
#                                 [--seconds S] [--flights A,B,...]
#                                 [--set KEY=VALUE ...]
#   --out DIR   keeps everything there (sequences, trajectories, JSON, each
#               run's report.html, linked from the summary); without it a
#               temporary folder is used and only results.json
#               (results_bar.json) and the reports (./benchmark_reports/) are
#               copied to the current folder.
#   --seconds S flight duration in paper mode (default 15; --full: Table II).
#   --flights   a subset, e.g. FW-01,FW-04 (bar: straight,circle,
#               straight-jitter,circle-jitter).
#   --set       a settings key for every SLAM run (repeatable), e.g.
#               --set System.pipelinePreprocessing=1; each run's settings
#               are then written to its folder (settings.yaml).
# Builds mono_fw, fw_synth, fw_stabilize and fw_geodetic in
# ${FWSLAM_BUILD_DIR:-build} if needed; mono_fw loads Vocabulary/fw_orb_vocab.bin.
# Python: /usr/bin/python3.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FWSLAM_BUILD_DIR:-$root/build}"
bin="$build/bin"
vocabulary="$root/Vocabulary/fw_orb_vocab.bin"
python=/usr/bin/python3
usage="usage: scripts/run_benchmark.sh [--full | --orbslam3-bar] [--out DIR] [--seconds S] [--flights A,B,...] [--set KEY=VALUE ...]"

kind=paper
full=0
out=""
seconds=""
flights=""
overrides=()
while (($#)); do
  case "$1" in
    --full) full=1 ;;
    --orbslam3-bar) kind=bar ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    --seconds) seconds="${2:?--seconds needs a value}"; shift ;;
    --flights) flights="${2:?--flights needs a list}"; shift ;;
    --set)
      [[ "${2:-}" =~ ^[A-Za-z0-9_.]+=.+$ ]] || { echo "run_benchmark.sh: --set needs KEY=VALUE, got '${2:-}'" >&2; exit 2; }
      overrides+=("$2"); shift ;;
    -h|--help) echo "$usage"; exit 0 ;;
    *) echo "run_benchmark.sh: unknown argument '$1'; $usage" >&2; exit 2 ;;
  esac
  shift
done
if [[ "$kind" == bar && "$full" == 1 ]]; then
  echo "run_benchmark.sh: --full and --orbslam3-bar exclude each other" >&2; exit 2
fi

if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build "$build" --target mono_fw fw_synth fw_stabilize fw_geodetic -j2 > /dev/null

keep=1
if [[ -z "$out" ]]; then
  keep=0
  out="$(mktemp -d "${TMPDIR:-/tmp}/fwslam_benchmark.XXXXXX")"
  trap 'rm -rf "$out"' EXIT
fi
mkdir -p "$out/sequences"
out="$(cd "$out" && pwd)"

# set_key FILE KEY VALUE: replaces the key's line in an OpenCV YAML settings
# file, or appends it.
set_key() {
  if grep -q "^$2:" "$1"; then
    sed -i "s|^$2:.*|$2: $3|" "$1"
  else
    echo "$2: $3" >> "$1"
  fi
}

# run_slam SEQUENCE SETTINGS DIR MODE: the one place that runs the SLAM system
# (mono_fw; MODE none = no preprocessing, stab = stabilizer only, full =
# stabilizer + enhancer). Leaves DIR/stats.json (the figures benchmark.py
# reads), DIR/CameraTrajectory.txt, DIR/run.log (mono_fw's summary), and
# DIR/time.txt and DIR/exit_status. Returns mono_fw's exit status.
run_slam() {
  local sequence="$1" settings="$2" dir="$3" mode="$4" flags=()
  mkdir -p "$dir"
  case "$mode" in
    none) flags=(--no-stabilizer --no-enhancer) ;;
    stab) flags=(--no-enhancer) ;;
    full) ;;
  esac
  if ((${#overrides[@]})); then
    cp "$settings" "$dir/settings.yaml"
    settings="$dir/settings.yaml"
    local override
    for override in "${overrides[@]}"; do set_key "$settings" "${override%%=*}" "${override#*=}"; done
  fi
  # DIR/time.txt: wall, user and system seconds of the whole process (its CPU
  # time does not depend on what else runs on the machine).
  local TIMEFORMAT="%R %U %S" status=0
  { time "$bin/mono_fw" "$vocabulary" "$settings" "$sequence" --out "$dir" --quiet "${flags[@]}" \
      > "$dir/run.log" 2> "$dir/stderr.log"; } 2> "$dir/time.txt" || status=$?
  echo "$status" > "$dir/exit_status"
  return "$status"
}

# evaluate RUN_DIR SEQUENCE: ATE of the run vs ground truth and GPS (skipped,
# with a note, when the run left no trajectory to score).
evaluate() {
  local dir="$1" sequence="$2"
  if [[ ! -s "$dir/CameraTrajectory.txt" ]]; then
    echo "   no trajectory in $dir" >&2; return 0
  fi
  "$python" "$root/scripts/evaluate_ate.py" --est "$dir/CameraTrajectory.txt" \
    --gt "$sequence/groundtruth.txt" --json "$dir/ate_gt.json" > "$dir/ate_gt.txt" 2>&1 ||
    echo "   ATE vs ground truth failed: $(tail -1 "$dir/ate_gt.txt")" >&2
  "$python" "$root/scripts/evaluate_ate.py" --est "$dir/CameraTrajectory.txt" \
    --gps "$sequence/gps.csv" --geodetic-tool "$bin/fw_geodetic" \
    --json "$dir/ate_gps.json" > "$dir/ate_gps.txt" 2>&1 ||
    echo "   ATE vs GPS failed: $(tail -1 "$dir/ate_gps.txt")" >&2
}

# render NAME FW_SYNTH_ARGS...: one sequence into $out/sequences/NAME; a
# sequence already rendered there with the same arguments is reused.
render() {
  local name="$1"; shift
  local dir="$out/sequences/$name"
  mkdir -p "$out/$name"
  if [[ -f "$dir/meta.json" && -f "$dir.args" && "$(cat "$dir.args")" == "$*" ]]; then
    echo "== $name: reusing $dir"; return 0
  fi
  echo "== $name: rendering (fw_synth $*)"
  rm -rf "$dir" "$dir.args"
  "$bin/fw_synth" "$@" --out "$dir" > "$dir.log"
  echo "$*" > "$dir.args"
  head -1 "$dir.log"
}

# slam_runs NAME SETTINGS MODE...: every mode on one flight, then its ATE.
slam_runs() {
  local name="$1" settings="$2"; shift 2
  local sequence="$out/sequences/$name" mode
  for mode in "$@"; do
    echo "== $name: SLAM ($mode)"
    if ! run_slam "$sequence" "$settings" "$out/$name/$mode" "$mode"; then
      echo "   run failed (exit status $(cat "$out/$name/$mode/exit_status")): $(tail -1 "$out/$name/$mode/stderr.log")" >&2
      continue
    fi
    grep -E "^(frames|initialized|never|speed) " "$out/$name/$mode/run.log" | sed 's/^/   /' || true
    evaluate "$out/$name/$mode" "$sequence"
  done
}

load_start="$(cut -d' ' -f1-3 /proc/loadavg)"
start_s=$SECONDS
declare -a names=()

if [[ "$kind" == paper ]]; then
  declare -A preset=([FW-01]=straight [FW-02]=slight [FW-03]=sharp [FW-04]=circle)
  declare -A seed=([FW-01]=1 [FW-02]=2 [FW-03]=3 [FW-04]=4)
  IFS=, read -r -a names <<< "${flights:-FW-01,FW-02,FW-03,FW-04}"
  if [[ "$full" == 1 ]]; then
    size=(--width 1920 --height 1080)
    duration=()  # the preset's Table II duration
    [[ -n "$seconds" ]] && duration=(--seconds "$seconds")
  else
    size=(--width 640 --height 360)
    duration=(--seconds "${seconds:-15}")
  fi
  for name in "${names[@]}"; do
    [[ -n "${preset[$name]:-}" ]] || { echo "run_benchmark.sh: unknown flight '$name' (FW-01..FW-04)" >&2; exit 2; }
    render "$name" --preset "${preset[$name]}" "${size[@]}" "${duration[@]}" --illumination outdoor \
      --seed "${seed[$name]}"
    settings="$out/sequences/$name/camera.yaml"
    if [[ "$full" == 1 ]]; then
      # The rendering camera's intrinsics, the paper camera's extractor settings.
      settings="$out/$name/settings.yaml"
      cp "$out/sequences/$name/camera.yaml" "$settings"
      for key in ORBextractor.nFeatures ORBextractor.scaleFactor ORBextractor.nLevels \
                 ORBextractor.iniThFAST ORBextractor.minThFAST; do
        set_key "$settings" "$key" "$(sed -n "s|^$key:[[:space:]]*||p" "$root/config/fw_1920x1080.yaml")"
      done
    fi
    echo "== $name: stabilizer alone (fw_stabilize)"
    "$bin/fw_stabilize" "$settings" "$out/sequences/$name" --out "$out/$name/stabilize" --save none \
      > "$out/$name/stabilize.log"
    grep "PSNR" "$out/$name/stabilize.log"
    slam_runs "$name" "$settings" none stab full
  done
  modes=none,stab,full
else
  # 163.29 m and 460.35 m (Table II FW-01, FW-04) in FW-01's 17.8 s; the
  # circle's 25.9 m/s on a 73 m radius banks 43 deg, so the bank limit is raised.
  declare -A synth_args=(
    [straight]="--preset straight --seconds 17.8 --speed 9.1736 --no-jitter --no-blur --seed 11"
    [circle]="--preset circle --seconds 17.8 --speed 25.8624 --max-bank 45 --no-jitter --no-blur --seed 12"
    [straight-jitter]="--preset straight --seconds 17.8 --speed 9.1736 --seed 11"
    [circle-jitter]="--preset circle --seconds 17.8 --speed 25.8624 --max-bank 45 --seed 12")
  IFS=, read -r -a names <<< "${flights:-straight,circle,straight-jitter,circle-jitter}"
  for name in "${names[@]}"; do
    [[ -n "${synth_args[$name]:-}" ]] || { echo "run_benchmark.sh: unknown bar flight '$name'" >&2; exit 2; }
    # shellcheck disable=SC2086  # the arguments are words on purpose
    render "$name" ${synth_args[$name]} --width 1280 --height 720
    settings="$out/$name/settings.yaml"
    cp "$out/sequences/$name/camera.yaml" "$settings"
    set_key "$settings" ORBextractor.nFeatures 2000
    slam_runs "$name" "$settings" full
  done
  modes=full
fi

load_end="$(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "== $(nproc) cores, load average $load_start at the start, $load_end at the end; $((SECONDS - start_s)) s"
echo
list="$(IFS=,; echo "${names[*]}")"
copy_reports=()
[[ "$keep" == 0 ]] && copy_reports=(--copy-reports "$PWD/benchmark_reports")
"$python" "$root/scripts/fwslam_eval/benchmark.py" "$kind" --out "$out" --flights "$list" --modes "$modes" \
  --info "load_average_start=$load_start" --info "load_average_end=$load_end" \
  --info "cores=$(nproc)" --info "benchmark_seconds=$((SECONDS - start_s))" --info "full=$full" \
  "${copy_reports[@]}"
results="$out/results.json"
[[ "$kind" == bar ]] && results="$out/results_bar.json"
if [[ "$keep" == 0 ]]; then
  cp "$results" .
  echo "(copied to ./$(basename "$results"); use --out DIR to keep the sequences and runs)"
fi
