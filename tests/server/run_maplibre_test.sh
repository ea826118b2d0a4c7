#!/usr/bin/env bash
# ctest entry for the MapLibre browser test: installs playwright-core with `npm ci` when needed, then runs
# maplibre_test.mjs. Exits 77 (ctest: skipped) when chromium, node or npm is missing.
# usage: run_maplibre_test.sh VOXEL_BINARY MAKE_DATASET_BINARY
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
for tool in /usr/bin/chromium node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "skipped: $tool is not installed (scripts/deps.sh installs it)"
    exit 77
  fi
done
voxel="$(realpath "$1")"
make_dataset="$(realpath "$2")"
cd "$here"
if [[ ! -f node_modules/playwright-core/package.json ]]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
exec node maplibre_test.mjs "$voxel" "$make_dataset"
