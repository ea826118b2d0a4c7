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
declare -A ms
for ((r = 0; r < rounds; ++r)); do
  for q in $presets; do
    for t in 1 2; do
      for which in old new; do
        bin=$old; [[ $which == new ]] && bin=$new
        v=$("$bin" "${scene[@]}" --quality "$q" --threads "$t" | tail -1 | sed 's/.*"ms_median":\([0-9.]*\).*/\1/')
        ms[$q,$t,$which]="${ms[$q,$t,$which]:-} $v"
      done
    done
  done
done
median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "| preset | threads | old ms | new ms | new / old |"
echo "|---|---:|---:|---:|---:|"
for q in $presets; do
  for t in 1 2; do
    o=$(median "${ms[$q,$t,old]}") n=$(median "${ms[$q,$t,new]}")
    echo "| $q | $t | $o | $n | $(awk -v o="$o" -v n="$n" 'BEGIN {printf "%.2f", n / o}') |"
  done
done
