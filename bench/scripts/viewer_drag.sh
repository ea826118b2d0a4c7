#!/usr/bin/env bash
# The viewer's frames shown while dragging at 1280 x 720 in headless Chromium, two voxel builds
# interleaved in one run (issue 28; tests/server/viewer_drag_bench.mjs does the work):
#   bench/scripts/viewer_drag.sh OLD/voxel NEW/voxel [ROUNDS] [DRAG_MS]
# NEW's build also gives voxel_test_make_dataset (the viewer test's `hills`). Prints each drag's
# figures with the load average, then both medians and NEW / OLD per round.
set -euo pipefail
old=$(realpath "$1") new=$(realpath "$2") rounds=${3:-5} drag_ms=${4:-3000}
make_dataset=$(realpath "$(dirname "$new")/../tests/server/voxel_test_make_dataset")
here="$(cd "$(dirname "$0")/../../tests/server" && pwd)"
cd "$here"
[[ -f node_modules/playwright-core/package.json ]] || npm ci --no-audit --no-fund --loglevel=error
exec node viewer_drag_bench.mjs "$old" "$new" "$make_dataset" "$rounds" "$drag_ms"
