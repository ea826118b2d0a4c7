#!/usr/bin/env bash
# One part of 64 of the issue's 2.27 G-sample mosaic (issue 27; not a ctest test, docs/scale.md):
# the Longyearbyen DEM repeated 36 x 48 times (47952 x 47280, a VRT made by make_mosaic_vrt.py),
# `--parts 64 --plan` and then `--part PART` alone (default 31, a part inside the map), each under
# /usr/bin/time -v: wall time and peak RSS (bench_big_mosaic.sh's steps with these sizes).
# Cost on a quiet 2-core machine: the plan reads all 2.27 G samples once (minutes: ~20 s a
# 200 M samples measured at load 13, so expect 2-4 minutes quiet), the part 1/64 of the ingest
# (~740 rows of 47952, about 30 s); disk: the plan's staging folder and the part's tiles, under
# 1 GB. Usage: [PART=31] bench/scripts/bench_part_of_64.sh [VOXEL_BINARY] [SCRATCH_DIR]
set -euo pipefail
NX=36 NY=48 PARTS=64 PART="${PART:-31}" exec "$(dirname "$0")/bench_big_mosaic.sh" "$@"
