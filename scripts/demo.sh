#!/usr/bin/env bash
# The main job, end to end on a built-in synthetic flapping-wing flight:
#   1. install missing packages and build (scripts/setup.sh),
#   2. render a jittered 640x360 flight with fw_synth (8 Hz flapping, motor
#      vibration, blur, outdoor illumination),
#   3. run the stabilizer alone and print its before/after table (fw_stabilize),
#   4. run the SLAM system on the raw images and evaluate its trajectory against
#      the sequence's GPS log and ground truth (scripts/evaluate_ate.py).
# Usage: scripts/demo.sh [OUT_DIR]   (default: ./fwslam_demo)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(mkdir -p "${1:-fwslam_demo}" && cd "${1:-fwslam_demo}" && pwd)"
bin="${FWSLAM_BUILD_DIR:-$root/build}/bin"

"$root/scripts/setup.sh"

sequence="$out/sequence"
echo "== Rendering a synthetic flapping-wing flight into $sequence"
rm -rf "$sequence"
"$bin/fw_synth" --preset slight --seconds 12 --flap-hz 7:9 --illumination outdoor --seed 7 \
  --out "$sequence"

echo "== Stabilizer alone (fw_stabilize)"
"$bin/fw_stabilize" "$sequence/camera.yaml" "$sequence" --out "$out/stabilized"

echo "== SLAM: stabilizer + enhancer + ORB tracking + local mapping (fw_run_slam)"
"$bin/fw_run_slam" "$sequence" --out "$out/slam"

echo "== ATE against GPS (Sim(3) alignment)"
/usr/bin/python3 "$root/scripts/evaluate_ate.py" --est "$out/slam/CameraTrajectory.txt" \
  --gps "$sequence/gps.csv" --geodetic-tool "$bin/fw_geodetic" \
  --json "$out/ate_gps.json" --plot "$out/ate_gps.png"
echo "== ATE against ground truth (Sim(3) alignment)"
/usr/bin/python3 "$root/scripts/evaluate_ate.py" --est "$out/slam/CameraTrajectory.txt" \
  --gt "$sequence/groundtruth.txt" --json "$out/ate_gt.json" --plot "$out/ate_gt.png"
echo "== Plots: $out/ate_gps.png $out/ate_gt.png"
