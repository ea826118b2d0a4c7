#!/usr/bin/env bash
# Big-mosaic benchmark (not a ctest test; docs/scale.md): a VRT of the Longyearbyen DEM repeated
# NX x NY times (NX=36 NY=48 is the issue's 47952 x 47280, 2.27 G samples), ingested as a
# partitioned ingest of PARTS parts: the plan, part PART alone, and (with ALL=1) every part and
# the finish; wall time and peak RSS (/usr/bin/time -v) of each step. Defaults are a small run
# (NX=4 NY=2, PARTS=4): do not run it big on a shared machine.
# With KEEP_PLAN=1 and a SCRATCH_DIR holding this mosaic's plan, the plan is not made again (it
# reads every sample: minutes at the issue's size), so the part can be timed on its own.
# Usage: NX=36 NY=48 PARTS=64 bench/scripts/bench_big_mosaic.sh [VOXEL_BINARY] [SCRATCH_DIR]
set -euo pipefail
bench=bench_big_mosaic
# shellcheck source=ingest_bench_setup.sh
source "$(dirname "$0")/ingest_bench_setup.sh" "$@"
# The VRT lies in the scratch folder, its source elsewhere: --allow-vrt-sources at every step.
nx="${NX:-4}" ny="${NY:-2}" parts="${PARTS:-4}" part="${PART:-0}"
vrt="$scratch/mosaic_${nx}x${ny}.vrt"
python3 "$here/make_mosaic_vrt.py" "$src" "$nx" "$ny" "$vrt" >&2
out="$scratch/mosaic"
printf '%-28s %10s %10s\n' "step" "seconds" "RSS MiB"
if [[ "${KEEP_PLAN:-0}" == 1 && -d "$scratch/.mosaic.parts" ]]; then
  echo "plan                         (kept from an earlier run)"
else
  rm -rf "$out" "$scratch/.mosaic.parts"
  read -r t r < <(measure "$voxel" ingest "$vrt" --out "$out" --parts "$parts" --allow-vrt-sources --plan)
  printf '%-28s %10s %10s\n' "plan" "$t" "$r"
fi
read -r t r < <(measure "$voxel" ingest "$vrt" --out "$out" --parts "$parts" --allow-vrt-sources --part "$part" -q)
printf '%-28s %10s %10s\n' "part $part of $parts" "$t" "$r"
if [[ "${ALL:-0}" == 1 ]]; then
  for ((k = 0; k < parts; ++k)); do
    [[ $k == "$part" ]] || "$voxel" ingest "$vrt" --out "$out" --parts "$parts" --allow-vrt-sources --part "$k" -q
  done
  read -r t r < <(measure "$voxel" ingest "$vrt" --out "$out" --parts "$parts" --allow-vrt-sources --finish -q)
  printf '%-28s %10s %10s\n' "finish" "$t" "$r"
  echo "dataset: $(du -sb "$out" | cut -f1) bytes"
fi
echo "(input $(gdalinfo "$vrt" | awk '/^Size is/ {print $3 $4}'); machine: $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg))"
