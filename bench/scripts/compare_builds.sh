#!/usr/bin/env bash
# Interleaved before/after timing of two voxel-bench builds on the issue-14 scene (Comanche C1W/D1,
# 1920x1080, distance 1000, x 512 y 800, 150 m, heading 0, pitch 0, fov 90):
#   bench/scripts/compare_builds.sh OLD/voxel-bench NEW/voxel-bench [ROUNDS] [PRESETS]
# Each round runs, for every preset and thread count, OLD then NEW (30 frames each, median); the
# table gives the median over rounds of those medians, so load from other processes falls on both.
set -euo pipefail
old=$1 new=$2 rounds=${3:-3} presets=${4:-"fast balanced high"}
data=${VOXEL_SHARED_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}/comanche
scene=(--map "$data/C1W.png:$data/D1.png" --width 1920 --height 1080 --distance 1000 --x 512 --y 800
       --alt 150 --heading 0 --pitch 0 --fov 90 --frames 30)
# shellcheck source=interleave.sh
source "$(dirname "$0")/interleave.sh"
run() { local bin=$old; [[ $3 == new ]] && bin=$new; "$bin" "${scene[@]}" --quality "$1" --threads "$2"; }
interleave "$rounds" "$presets" "old new" run
echo "| preset | threads | old ms | new ms | new / old |"
echo "|---|---:|---:|---:|---:|"
for q in $presets; do
  for t in 1 2; do
    o=$(median "${ms[$q,$t,old]}") n=$(median "${ms[$q,$t,new]}")
    echo "| $q | $t | $o | $n | $(ratio "$n" "$o") |"
  done
done
