#!/usr/bin/env bash
# The main job, end to end on a built-in synthetic flapping-wing flight:
#   1. install missing packages and build (scripts/setup.sh),
#   2. render a jittered 640x360 flight with fw_synth (8 Hz flapping, motor
#      vibration, blur, outdoor illumination),
#   3. run the stabilizer alone and print its before/after table (fw_stabilize),
#   4. run FW-ORB-SLAM (mono_fw: stabilizer + enhancer + tracking + local
#      mapping, with the project's vocabulary and the sequence's camera.yaml),
#   5. evaluate its trajectory against the sequence's GPS log and ground truth
#      (scripts/evaluate_ate.py) and print the results and the plot paths.
# Usage: scripts/demo.sh [OUT_DIR]   (default: ./fwslam_demo)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$(mkdir -p "${1:-fwslam_demo}" && cd "${1:-fwslam_demo}" && pwd)"
bin="${FWSLAM_BUILD_DIR:-$root/build}/bin"
python=/usr/bin/python3

"$root/scripts/setup.sh"

sequence="$out/sequence"
echo "== Rendering a synthetic flapping-wing flight into $sequence"
rm -rf "$sequence"
"$bin/fw_synth" --preset slight --seconds 12 --flap-hz 7:9 --illumination outdoor --seed 7 \
  --out "$sequence"

echo "== Stabilizer alone (fw_stabilize)"
"$bin/fw_stabilize" "$sequence/camera.yaml" "$sequence" --out "$out/stabilized"

echo "== FW-ORB-SLAM (mono_fw)"
"$bin/mono_fw" "$root/Vocabulary/fw_orb_vocab.bin" "$sequence/camera.yaml" "$sequence" --out "$out/slam"

echo "== ATE against GPS (Sim(3) alignment)"
"$python" "$root/scripts/evaluate_ate.py" --est "$out/slam/CameraTrajectory.txt" \
  --gps "$sequence/gps.csv" --geodetic-tool "$bin/fw_geodetic" \
  --json "$out/ate_gps.json" --plot "$out/ate_gps.png"
echo "== ATE against ground truth (Sim(3) alignment)"
"$python" "$root/scripts/evaluate_ate.py" --est "$out/slam/CameraTrajectory.txt" \
  --gt "$sequence/groundtruth.txt" --json "$out/ate_gt.json" --plot "$out/ate_gt.png"

echo "== Results"
"$python" - "$out" <<'EOF'
import json, os, sys
out = sys.argv[1]
def load(name):
    with open(os.path.join(out, name), encoding="utf-8") as f:
        return json.load(f)
stats = load("slam/stats.json")["summary"]
psnr = load("stabilized/stabilization.json")["psnr"]
gps, gt = load("ate_gps.json"), load("ate_gt.json")
print(f"inter-frame PSNR   {psnr['before_db']:.2f} dB raw -> {psnr['after_db']:.2f} dB stabilized")
print(f"tracked            {100 * stats['tracked_fraction']:.1f} % of {stats['frames']} frames, "
      f"{stats['keyframes']} keyframes, {stats['map_points']} map points, {stats['fps']:.1f} FPS")
print(f"ATE vs GPS         {gps['ate_m']['rmse']:.3f} m RMSE (scale {gps['scale']:.3f}, {gps['pairs']} pairs)")
print(f"ATE vs truth       {gt['ate_m']['rmse']:.3f} m RMSE (scale {gt['scale']:.3f}, {gt['pairs']} pairs)")
EOF
echo "== Plots: $out/ate_gps.png $out/ate_gt.png"
echo "== Outputs: $out/slam (CameraTrajectory.txt KeyFrameTrajectory.txt MapPoints.ply stats.json)"
