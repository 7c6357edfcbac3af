#!/usr/bin/env bash
# The referee of refactors: renders the straight, jittered and loop test
# fixtures (the same fw_synth arguments as tests/sequences/CMakeLists.txt),
# runs mono_fw on each in deterministic mode (System.deterministic: 1) with the
# vocabulary, and prints the SHA-256 of CameraTrajectory.txt and
# KeyFrameTrajectory.txt. A change meant to keep behaviour must keep every hash.
#
# Usage: scripts/deterministic_hashes.sh [BUILD_DIR] [WORK_DIR]
#   BUILD_DIR  default: $FWSLAM_BUILD_DIR or ./build (binaries in BUILD_DIR/bin)
#   WORK_DIR   default: /tmp/fwslam_deterministic (renders are reused)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${FWSLAM_BUILD_DIR:-$root/build}}"
work="${2:-/tmp/fwslam_deterministic}"
bin="$build/bin"
for tool in fw_synth mono_fw; do
  [[ -x "$bin/$tool" ]] || { echo "deterministic_hashes: $bin/$tool: not built" >&2; exit 1; }
done
mkdir -p "$work"

declare -A fixtures=(
  [straight_clean]="--preset straight --seconds 10 --no-jitter --seed 11"
  [straight_flap8]="--preset straight --seconds 10 --flap-hz 7.8:8.2 --seed 13"
  [circle_loop]="--preset circle --seconds 12 --speed 20 --max-bank 50 --no-jitter --no-blur --seed 12"
)

for name in straight_clean straight_flap8 circle_loop; do
  sequence="$work/seq_$name"
  if [[ ! -f "$sequence/times.txt" ]]; then
    # shellcheck disable=SC2086  # the arguments are words
    "$bin/fw_synth" ${fixtures[$name]} --out "$sequence" >/dev/null
  fi
  settings="$work/$name.yaml"
  cp "$sequence/camera.yaml" "$settings"
  printf '\nSystem.deterministic: 1\n' >>"$settings"
  out="$work/run_$name"
  rm -rf "$out"
  "$bin/mono_fw" "$root/Vocabulary/fw_orb_vocab.bin" "$settings" "$sequence" --out "$out" --quiet >/dev/null
  for file in CameraTrajectory.txt KeyFrameTrajectory.txt; do
    printf '%s %s/%s\n' "$(sha256sum "$out/$file" | cut -c1-16)" "$name" "$file"
  done
done
