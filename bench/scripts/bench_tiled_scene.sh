#!/usr/bin/env bash
# The issue-14 scene (Comanche C1W/D1, 1920x1080, distance 1000, x 512 y 800, 150 m, heading 0,
# pitch 0, fov 90) over the map pair and over the same terrain ingested as tiled datasets (256^2
# tiles: 16 at level 0, three levels; 8- and 16-bit heights), interleaved per round:
#   bench/scripts/bench_tiled_scene.sh BUILD_DIR [ROUNDS] [PRESETS]
# Prints per preset and thread count the median over rounds of each frame median, and the ratios
# tiled / map pair and 16-bit / 8-bit. The datasets are written once under $VOXEL_BENCH_DATA
# (default /tmp/voxel-bench-data): the PNGs given a UTM grid of 1 m cells (gdal_translate) so that
# `voxel ingest` takes the colour map as imagery; periodic (the maps tile), no hillshade.
set -euo pipefail
build="$(realpath "${1:?usage: bench_tiled_scene.sh BUILD_DIR [ROUNDS] [PRESETS]}")"
rounds=${2:-5} presets=${3:-"fast balanced"}
data=${VOXEL_SHARED_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}/comanche
out="${VOXEL_BENCH_DATA:-/tmp/voxel-bench-data}/c1w"
mkdir -p "$out"
for bits in 8 16; do
  if [[ ! -f "$out/t$bits/manifest.json" ]]; then
    grid=(-q -a_srs EPSG:32633 -a_ullr 500000 5000000 501024 4998976)
    gdal_translate "${grid[@]}" "$data/D1.png" "$out/D1.tif"
    gdal_translate "${grid[@]}" "$data/C1W.png" "$out/C1W.tif"
    "$build/app/voxel" ingest "$out/D1.tif" --imagery "$out/C1W.tif" --out "$out/t$bits" --bits "$bits" --tile 256 \
      --hillshade none --color imagery --fill-distance 0 --periodic --force > /dev/null
  fi
done
view=(--width 1920 --height 1080 --distance 1000 --x 512 --y 800 --alt 150 --heading 0 --pitch 0 --fov 90 --frames 30)
# shellcheck source=interleave.sh
source "$(dirname "$0")/interleave.sh"
run() {
  local src=(--dataset "$out/$3" --curvature off)
  [[ $3 == map ]] && src=(--map "$data/C1W.png:$data/D1.png")
  "$build/bench/voxel-bench" "${src[@]}" "${view[@]}" --quality "$1" --threads "$2"
}
interleave "$rounds" "$presets" "map t8 t16" run
echo "| preset | threads | map pair ms | tiled 8-bit ms | tiled 16-bit ms | tiled 8 / map | 16 / 8-bit |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for q in $presets; do
  for t in 1 2; do
    m=$(median "${ms[$q,$t,map]}") a=$(median "${ms[$q,$t,t8]}") b=$(median "${ms[$q,$t,t16]}")
    echo "| $q | $t | $m | $a | $b | $(ratio "$a" "$m") | $(ratio "$b" "$a") |"
  done
done
