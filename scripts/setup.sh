#!/usr/bin/env bash
# Installs the Debian packages FW-ORB-SLAM needs (only those missing; silent
# when everything is there) and builds the project in ./build with -j2.
# Usage: scripts/setup.sh [extra cmake -D options...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(build-essential cmake ninja-build pkg-config
          libopencv-dev libopencv-contrib-dev libeigen3-dev libceres-dev
          libsuitesparse-dev libgeographiclib-dev zlib1g-dev libgtest-dev
          python3-numpy python3-matplotlib python3-geographiclib)
"$root/scripts/install_packages.sh" "${packages[@]}"

build="${FWSLAM_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j2
