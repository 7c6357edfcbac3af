#!/usr/bin/env bash
# Per-stage time per frame of the preprocessing front-end (flow, fit, fft,
# remap, enhance, colour) at 1920x1080 and 640x480 on one core.
#   bash scripts/benchmark_preprocess.sh [--frames N] [--colour | --colour-input] [--settings FILE]
# Builds fw_bench_preprocess in ${FWSLAM_BUILD_DIR:-build} if needed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FWSLAM_BUILD_DIR:-$root/build}"
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
fi
cmake --build "$build" --target fw_bench_preprocess -j2 > /dev/null
# taskset pins the run to one core when available (the target is per core).
if command -v taskset > /dev/null; then
  exec taskset -c 0 "$build/bin/fw_bench_preprocess" --threads 1 "$@"
fi
exec "$build/bin/fw_bench_preprocess" --threads 1 "$@"
