#!/usr/bin/env bash
# The test command: installs and builds as needed, then runs the CTest suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "${FWSLAM_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j2 "$@"
