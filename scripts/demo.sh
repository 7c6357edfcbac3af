#!/usr/bin/env bash
# The main job, end to end on a built-in synthetic flapping-wing flight:
#   1. install missing packages and build (scripts/setup.sh),
#   2. render a jittered 640x360 flight with fw_synth (8 Hz flapping, motor
#      vibration, blur, outdoor illumination),
#   3. run the stabilizer alone and print its before/after table (fw_stabilize),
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

echo "== Done: stabilized frames and stabilization.json in $out/stabilized"
