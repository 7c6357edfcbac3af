#!/usr/bin/env bash
# What the live viewer costs (issue #19): mono_fw on a sequence, as fast as it
# goes, without --viewer (plain), with --viewer and no page (viewer), with a
# reader of the stream that costs nothing itself (stream: curl, as a page on
# another computer would be), and with a page open in headless Chromium on
# this machine (page: tests/viewer/browser/watch_viewer.cjs; the browser's
# own software rendering then competes for the same cores). Readers connect
# as soon as the address is printed. Prints per run the FPS, the median time per frame
# and mono_fw's viewer line (the tracking thread's cost per frame with a page
# open, the viewer thread's time per message).
# Usage: scripts/benchmark_viewer.sh [SEQUENCE [FRAMES [REPEATS]]]
#   default: build/test_data/straight_flap8 (the CTest fixture), 300 frames, 2 repeats.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FWSLAM_BUILD_DIR:-$root/build}"
sequence="${1:-$build/test_data/straight_flap8}"
frames="${2:-300}"
repeats="${3:-2}"
[[ -f "$sequence/camera.yaml" ]] || { echo "benchmark_viewer.sh: $sequence/camera.yaml not found" >&2; exit 2; }
export FWSLAM_NODE_MODULES="$build/browser_tests/node_modules"
out="$(mktemp -d "${TMPDIR:-/tmp}/fwslam_viewer_bench.XXXXXX")"
trap 'rm -rf "$out"' EXIT
run() {  # run MODE N
  local mode="$1" dir="$out/$1_$2" flags=()
  [[ "$mode" != plain ]] && flags=(--viewer 127.0.0.1:0)
  "$build/bin/mono_fw" "$root/Vocabulary/fw_orb_vocab.bin" "$sequence/camera.yaml" "$sequence" --out "$dir" \
    --max-frames "$frames" --quiet --no-report "${flags[@]}" > "$dir.log" 2> "$dir.err" &
  local pid=$!
  local url=""
  if [[ "$mode" == page || "$mode" == stream ]]; then
    for _ in $(seq 100); do
      url="$(grep -o 'http://[^ ]*' "$dir.err" || true)"
      [[ -n "$url" ]] && break
      sleep 0.1
    done
  fi
  if [[ "$mode" == page ]]; then
    node "$root/tests/viewer/browser/watch_viewer.cjs" "$url" > "$dir.page" 2>&1 || true
  elif [[ "$mode" == stream ]]; then
    curl -sN "${url}events" > /dev/null || true  # Ends when mono_fw stops serving.
  fi
  wait "$pid"
  printf '%-6s %s | %s\n' "$mode" "$(grep -E '^speed' "$dir.log")" "$(grep -E '^median ms   per frame' "$dir.log")"
  grep -E '^viewer' "$dir.log" | sed 's/^/       /' || true
  [[ -f "$dir.page" ]] && sed 's/^/       /' "$dir.page"
  return 0
}
echo "== $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); $sequence, $frames frames"
for repeat in $(seq "$repeats"); do
  for mode in plain viewer stream page; do run "$mode" "$repeat"; done
done
echo "== load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
