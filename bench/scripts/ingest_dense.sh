#!/usr/bin/env bash
# Dense ingest benchmark of issue 27 (not a ctest test): `voxel ingest` against `gdaldem hillshade`
# on the same mosaic, interleaved (ROUNDS rounds of one ingest then one gdaldem, so that load from
# other processes falls on both alike), with the output's size on disk beside each time.
# The mosaic is a VRT of the Longyearbyen DEM (data/ or the shared data) repeated COLS x ROWS times
# side by side (6 x 8 by default: 7992 x 7880, 63 M samples), each copy a VRT with its own shifted
# geotransform (gdal_translate -of VRT -a_ullr), joined with gdalbuildvrt.
# Prints per round: wall seconds, CPU seconds (user + sys), peak RSS, bytes on disk (du -sb) of
# the dataset's PNG tiles and of its texel store (.tilestore), and gdaldem's; then the median
# wall-time ratio and the load average before and after.
# The copies' VRTs name the DEM, outside SCRATCH_DIR, so the ingest passes
# --allow-vrt-sources (docs/ingest.md, VRT inputs).
# BEFORE=OTHER_VOXEL_BINARY adds, first in every round, an ingest by that build (e.g. main's), and
# its wall time over gdaldem's to the line: before and after measured under the same load.
# Usage: [COLS=6 ROWS=8 ROUNDS=3 BEFORE=BIN] bench/scripts/ingest_dense.sh [VOXEL_BINARY] [SCRATCH_DIR]
set -euo pipefail
bench=ingest_dense
# shellcheck source=ingest_bench_setup.sh
source "$(dirname "$0")/ingest_bench_setup.sh" "$@"
command -v gdalbuildvrt >/dev/null || { echo "$bench: gdalbuildvrt (gdal-bin) is missing" >&2; exit 2; }
cols="${COLS:-6}" rows="${ROWS:-8}" rounds="${ROUNDS:-3}"

# The mosaic: copy (i, j) is the DEM moved by i widths east and j heights south.
read -r w h < <(gdalinfo "$src" | awk '/^Size is/ {gsub(",", ""); print $3, $4}')
read -r x0 y0 < <(gdalinfo "$src" | awk -F'[(,)]' '/^Origin =/ {print $2 + 0, $3 + 0}')
read -r dx dy < <(gdalinfo "$src" | awk -F'[(,)]' '/^Pixel Size =/ {print $2 + 0, $3 + 0}')
mosaic="$scratch/mosaic_${cols}x${rows}.vrt"
if [[ ! -f "$mosaic" ]]; then
  parts=()
  for ((j = 0; j < rows; ++j)); do
    for ((i = 0; i < cols; ++i)); do
      part="$scratch/part_${i}_${j}.vrt"
      read -r ulx uly lrx lry < <(awk -v x0="$x0" -v y0="$y0" -v dx="$dx" -v dy="$dy" -v w="$w" -v h="$h" \
        -v i="$i" -v j="$j" 'BEGIN {printf "%.6f %.6f %.6f %.6f\n", x0 + i*w*dx, y0 + j*h*dy, x0 + (i+1)*w*dx, y0 + (j+1)*h*dy}')
      gdal_translate -q -of VRT -a_ullr "$ulx" "$uly" "$lrx" "$lry" "$src" "$part"
      parts+=("$part")
    done
  done
  gdalbuildvrt -q "$mosaic" "${parts[@]}"
fi
read -r mw mh < <(gdalinfo "$mosaic" | awk '/^Size is/ {gsub(",", ""); print $3, $4}')

# run CMD...: "wall_s cpu_s rss_mib" of CMD under /usr/bin/time.
run() {
  local log="$scratch/time.log"
  /usr/bin/time -f '%e %U %S %M' "$@" > /dev/null 2> "$log" || { cat "$log" >&2; return 1; }
  tail -1 "$log" | awk '{printf "%.2f %.2f %.0f\n", $1, $2 + $3, $4 / 1024}'
}
bytes() { if [[ -e "$1" ]]; then du -sb "$1" | cut -f1; else echo 0; fi; }

echo "mosaic: $mw x $mh ($(( mw * mh / 1000000 )) M samples), $cols x $rows copies of $(basename "$src")"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) ($(nproc) cores)"
printf '%-5s | %8s %8s %7s %13s %13s | %8s %8s %7s %13s | %s\n' round "ingest s" "cpu s" "RSS MiB" "tile bytes" \
  "store bytes" "gdaldem" "cpu s" "RSS MiB" "bytes" ratio
ratios=()
for ((r = 1; r <= rounds; ++r)); do
  if [[ -n "${BEFORE:-}" ]]; then
    rm -rf "$scratch/ds"
    read -r bt bc br < <(run "$BEFORE" ingest "$mosaic" --allow-vrt-sources --out "$scratch/ds" --force -q)
  fi
  rm -rf "$scratch/ds" "$scratch/hillshade.tif"
  read -r it ic ir < <(run "$voxel" ingest "$mosaic" --allow-vrt-sources --out "$scratch/ds" --force -q)
  store=$(bytes "$scratch/ds/.tilestore")
  tiles=$(( $(bytes "$scratch/ds") - store ))
  read -r gt gc gr < <(run gdaldem hillshade -q "$mosaic" "$scratch/hillshade.tif")
  gb=$(bytes "$scratch/hillshade.tif")
  ratio=$(awk -v a="$it" -v b="$gt" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')
  ratios+=("$ratio")
  before=""
  [[ -n "${BEFORE:-}" ]] && before=$(awk -v a="$bt" -v c="$bc" -v b="$gt" 'BEGIN { printf " | before: %s s, cpu %s s, ratio %.2f", a, c, a / b }')
  printf '%-5s | %8s %8s %7s %13s %13s | %8s %8s %7s %13s | %s%s\n' "$r" "$it" "$ic" "$ir" "$tiles" "$store" \
    "$gt" "$gc" "$gr" "$gb" "$ratio" "$before"
done
median=$(printf '%s\n' "${ratios[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
echo "median ingest / gdaldem wall time: $median"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
