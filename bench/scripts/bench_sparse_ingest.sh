#!/usr/bin/env bash
# Sparse-DEM ingest benchmark of issue 10 (not a ctest test): `voxel ingest` beside
# `gdaldem hillshade` on the same 2581 x 1998 DEM with 93 % nodata (made from Longyearbyen by
# make_sparse_dem.py), interleaved A B A B ... RUNS times; prints each run and the medians of wall
# time and peak RSS (/usr/bin/time -v) and the ratio of the medians.
# Usage: bench/scripts/bench_sparse_ingest.sh [VOXEL_BINARY] [SCRATCH_DIR]   (RUNS=5 by default)
set -euo pipefail
bench=bench_sparse_ingest
# shellcheck source=ingest_bench_setup.sh
source "$(dirname "$0")/ingest_bench_setup.sh" "$@"
runs="${RUNS:-5}"
dem="$scratch/sparse_2581x1998.tif"
[[ -f "$dem" ]] || "$here/make_sparse_dem.py" "$src" "$dem" >&2

median() { sort -n | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

: > "$scratch/v.txt"; : > "$scratch/g.txt"
printf '%-4s %10s %8s | %10s %8s\n' run "ingest s" "MiB" "gdaldem s" "MiB"
for k in $(seq "$runs"); do
  read -r vt vr < <(measure "$voxel" ingest "$dem" --out "$scratch/ds" --force)
  read -r gt gr < <(measure gdaldem hillshade -q "$dem" "$scratch/hillshade.tif")
  echo "$vt $vr" >> "$scratch/v.txt"; echo "$gt $gr" >> "$scratch/g.txt"
  printf '%-4s %10s %8s | %10s %8s\n' "$k" "$vt" "$vr" "$gt" "$gr"
done
vt=$(cut -d' ' -f1 "$scratch/v.txt" | median); vr=$(cut -d' ' -f2 "$scratch/v.txt" | median)
gt=$(cut -d' ' -f1 "$scratch/g.txt" | median); gr=$(cut -d' ' -f2 "$scratch/g.txt" | median)
echo "median: ingest $vt s, $vr MiB; gdaldem $gt s, $gr MiB; ratio $(awk -v a="$vt" -v b="$gt" 'BEGIN {printf "%.2f", a / b}')"
echo "(machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); scratch: $scratch)"
