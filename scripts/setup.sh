#!/usr/bin/env bash
# Installs the Debian packages FW-ORB-SLAM needs (only those missing; silent
# when everything is there), Node.js if there is none and the browser tests'
# npm packages, and builds the project in ./build with -j2.
# Usage: scripts/setup.sh [extra cmake -D options...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(build-essential cmake ninja-build pkg-config
          libopencv-dev libopencv-contrib-dev libeigen3-dev libceres-dev
          libsuitesparse-dev libgeographiclib-dev zlib1g-dev libgtest-dev
          python3-numpy python3-matplotlib python3-geographiclib
          libcpp-httplib-dev chromium chromium-driver)
# Node.js and npm run the viewer's browser test; any installed ones do (a
# NodeSource nodejs package brings its own npm), else Debian's.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
"$root/scripts/install_packages.sh" "${packages[@]}"

build="${FWSLAM_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j2

# playwright-core for the browser test (tests/viewer/CMakeLists.txt), from the
# npm registry at the locked version; it uses Debian's chromium, downloads none.
browser_tests="$build/browser_tests"
lock="$root/tests/viewer/browser/package-lock.json"
if ! cmp -s "$lock" "$browser_tests/package-lock.json" || [[ ! -d "$browser_tests/node_modules/playwright-core" ]]; then
  echo "setup: installing the browser tests' npm packages into $browser_tests"
  mkdir -p "$browser_tests"
  cp "$root/tests/viewer/browser/package.json" "$lock" "$browser_tests/"
  (cd "$browser_tests" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi
