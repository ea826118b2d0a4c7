# Shared loop of the interleaved render timings (bench_tiled_scene.sh, compare_builds.sh), sourced:
#   source "$(dirname "$0")/interleave.sh"
# interleave ROUNDS PRESETS SOURCES FN: each round runs, for every preset, thread count (1, 2) and
# source in that order, `FN PRESET THREADS SOURCE` (a voxel-bench command line) and appends its
# ms_median to ms[PRESET,THREADS,SOURCE], so load from other processes falls on every source alike.
# median "LIST" prints the median of a list of numbers; ratio A B prints A / B to two decimals.
declare -A ms
interleave() {
  local rounds=$1 presets=$2 sources=$3 fn=$4 r q t s v
  for ((r = 0; r < rounds; ++r)); do
    for q in $presets; do
      for t in 1 2; do
        for s in $sources; do
          v=$("$fn" "$q" "$t" "$s" | tail -1 | sed 's/.*"ms_median":\([0-9.]*\).*/\1/')
          ms[$q,$t,$s]="${ms[$q,$t,$s]:-} $v"
        done
      done
    done
  done
}
median() { tr ' ' '\n' <<<"$1" | grep . | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
