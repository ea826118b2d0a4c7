# Shared setup of the ingest benchmarks (bench_ingest.sh, bench_sparse_ingest.sh), sourced as
#   bench=NAME; source "$(dirname "$0")/ingest_bench_setup.sh" "$@"
# Sets here, root, voxel (argument 1, default build/app/voxel), scratch (argument 2, default a new
# /tmp/voxel_NAME.XXXXXX), src (the Longyearbyen DEM: shared data, else data/), and defines
# measure CMD...: runs CMD under /usr/bin/time -v and prints "seconds peak_rss_mib".
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
voxel="${1:-$root/build/app/voxel}"
scratch="${2:-$(mktemp -d "/tmp/voxel_${bench}.XXXXXX")}"
src="$root/../shared/data/geotiff/longyearbyen_DEM_1995.tif"
[[ -f "$src" ]] || src="$root/data/longyearbyen_DEM_1995.tif"
[[ -x "$voxel" ]] || { echo "$bench: no voxel binary at $voxel" >&2; exit 2; }
command -v gdaldem >/dev/null || { echo "$bench: gdaldem (gdal-bin) is missing" >&2; exit 2; }
mkdir -p "$scratch"

measure() {
  local log="$scratch/time.log"
  /usr/bin/time -v "$@" > /dev/null 2> "$log" || { cat "$log" >&2; return 1; }
  awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = (n == 3) ? t[1]*3600 + t[2]*60 + t[3] : t[1]*60 + t[2]}
              /Maximum resident set size/ {r = $2 / 1024} END {printf "%.2f %.0f\n", s, r}' "$log"
}
