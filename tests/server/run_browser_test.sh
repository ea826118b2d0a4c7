#!/usr/bin/env bash
# ctest entry for the browser tests (viewer_test.mjs, maplibre_test.mjs): installs playwright-core
# with `npm ci` when needed, then runs SCRIPT. Exits 77 (ctest: skipped) when chromium, node or npm
# is missing.
# usage: run_browser_test.sh SCRIPT.mjs VOXEL_BINARY MAKE_DATASET_BINARY
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
for tool in /usr/bin/chromium node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "skipped: $tool is not installed (scripts/deps.sh installs it)"
    exit 77
  fi
done
script="$1"
voxel="$(realpath "$2")"
make_dataset="$(realpath "$3")"
cd "$here"
if [[ ! -f node_modules/playwright-core/package.json ]]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
exec node "$script" "$voxel" "$make_dataset"
