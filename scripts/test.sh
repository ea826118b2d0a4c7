#!/usr/bin/env bash
# The test command: installs what is needed (Debian 12), configures, builds and runs every test.
# Usage: bash scripts/test.sh            (BUILD_DIR=build by default; VOXEL_SANITIZE=ON for ASan/UBSan)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVOXEL_SANITIZE="${VOXEL_SANITIZE:-OFF}"
cmake --build "$BUILD_DIR" -j"$(nproc)"
cd "$BUILD_DIR"
ctest --output-on-failure -j"$(nproc)" --timeout 600
