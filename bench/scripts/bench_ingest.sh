#!/usr/bin/env bash
# Ingest benchmark (not a ctest test): wall time and peak RSS (/usr/bin/time -v) of
# `voxel ingest` beside `gdaldem hillshade` on the same input, in the same run, for
#   1. the largest real DEM of the shared data (longyearbyen_DEM_1995.tif, 1332 x 985), and
#   2. a large synthetic DEM made with GDAL (Longyearbyen upsampled with cubic resampling,
#      SIZE x SIZE*985/1332 samples; SIZE=4096 by default, e.g. SIZE=16384 for 16384 x 12114).
# Usage: bench/scripts/bench_ingest.sh [VOXEL_BINARY] [SCRATCH_DIR]
set -euo pipefail
bench=bench_ingest
# shellcheck source=ingest_bench_setup.sh
source "$(dirname "$0")/ingest_bench_setup.sh" "$@"
size="${SIZE:-4096}"

height=$(( size * 985 / 1332 ))
synthetic="$scratch/synthetic_${size}.tif"
if [[ ! -f "$synthetic" ]]; then
  echo "making $synthetic ($size x $height, Float32) with gdal_translate -r cubic ..." >&2
  gdal_translate -q -r cubic -outsize "$size" "$height" -ot Float32 \
    -co TILED=YES -co COMPRESS=DEFLATE -co PREDICTOR=3 -co BIGTIFF=IF_SAFER "$src" "$synthetic"
fi

printf '%-34s %12s %10s | %12s %10s | %s\n' "input" "ingest s" "RSS MiB" "gdaldem s" "RSS MiB" "time ratio"
for dem in "$src" "$synthetic"; do
  read -r w h < <(gdalinfo "$dem" | awk '/^Size is/ {gsub(",", ""); print $3, $4}')
  read -r it ir < <(measure "$voxel" ingest "$dem" --out "$scratch/ds" --force)
  read -r gt gr < <(measure gdaldem hillshade -q "$dem" "$scratch/hillshade.tif")
  ratio=$(awk -v a="$it" -v b="$gt" 'BEGIN { printf "%.1f", (b > 0 ? a / b : 0) }')
  printf '%-34s %12s %10s | %12s %10s | %s\n' "$(basename "$dem") ${w}x${h}" "$it" "$ir" "$gt" "$gr" "$ratio"
done
echo "(machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo); scratch: $scratch)"
