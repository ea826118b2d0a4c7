#!/usr/bin/env bash
# First views against warm ones (issue 27; not a ctest test, docs/scale.md): an 8192^2 dataset
# ingested by `voxel ingest` (the Longyearbyen DEM repeated 7 x 9 times, cut to 8192 x 8192; made
# once under $VOXEL_BENCH_DATA and reused, ~15-30 s), then per round a freshly started server: the
# first 1280x720 `fast` PNG view and views of parts it has not seen (other places and headings),
# each timed once (curl time_total, the render from X-Voxel-Render-Ms), then the same views again
# on the same server (warm); and the server's PNG decodes over the cold views
# (voxel_tile_png_decodes_total: 0 when the ingest's store answers them). The store's pages are in
# the page cache (the ingest or an earlier round wrote or read them): the state of a dataset just
# ingested. Prints the medians over the rounds; with BASE_BUILD_DIR both builds run interleaved,
# each round a fresh server of each. About 1 s a round after the ingest.
# usage: bench/scripts/first_views.sh BUILD_DIR [BASE_BUILD_DIR]   (ROUNDS=5 by default)
set -euo pipefail
build="$(realpath "${1:?usage: first_views.sh BUILD_DIR [BASE_BUILD_DIR]}")"
base="${2:+$(realpath "$2")}"
rounds="${ROUNDS:-5}"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
source "$root/scripts/serve_port.sh"
data="${VOXEL_BENCH_DATA:-/tmp/voxel-bench-data}/first8192"
work="$(mktemp -d /tmp/voxel-first-views-XXXXXX)"
server_pid=""
trap '[[ -n "$server_pid" ]] && kill "$server_pid" 2>/dev/null; rm -rf "$work"' EXIT

src="$root/../shared/data/geotiff/longyearbyen_DEM_1995.tif"
[[ -f "$src" ]] || src="$root/data/longyearbyen_DEM_1995.tif"
mkdir -p "$data"
# A dataset ingested before crs.earth_radius_m (docs/design.md) makes the first view open PROJ:
# ingest again with BUILD then.
if [[ ! -f "$data/datasets/lyb8192/manifest.json" ]] || ! grep -q earth_radius_m "$data/datasets/lyb8192/manifest.json"; then
  /usr/bin/python3 "$here/make_mosaic_vrt.py" "$src" 7 9 "$data/mosaic.vrt" >&2
  gdal_translate -q -of VRT -srcwin 0 0 8192 8192 "$data/mosaic.vrt" "$data/dem8192.vrt"
  mkdir -p "$data/datasets"
  t0=$(date +%s.%N)
  "$build/app/voxel" ingest "$data/dem8192.vrt" --out "$data/datasets/lyb8192" --allow-vrt-sources --force -q
  echo "ingested 8192^2 in $(echo "$(date +%s.%N) - $t0" | bc -l | xargs printf '%.1f') s" >&2
fi

echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"

start_server() {  # BUILD: sets $port and $server_pid
  echo "{\"bind\": \"127.0.0.1\", \"port\": 0, \"datasets\": \"$data/datasets\", \"log_level\": \"warn\", \"tile_cache_mb\": 2048}" > "$work/serve.json"
  "$1/app/voxel" serve --config "$work/serve.json" > "$work/serve.out" 2> "$work/serve.err" &
  server_pid=$!
  port="$(serve_port "$work/serve.out")" || { echo "server did not start"; cat "$work/serve.err"; exit 1; }
}
stop_server() { kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; server_pid=""; }

# The first view, then five parts of the map the server has not seen (x y heading).
views=("4096 4096 0" "1200 1500 135" "7000 6800 300" "1500 7000 45" "7000 1300 220" "4096 2500 90")
labels=("first view" "unseen part 1" "unseen part 2" "unseen part 3" "unseen part 4" "unseen part 5")
url() {
  echo "http://127.0.0.1:$port/v1/render?dataset=lyb8192&x=$1&y=$2&heading=$3&alt=150&alt_ref=agl&pitch=-8&width=1280&height=720&distance=1500&quality=fast&format=png"
}
# time_view X Y H: prints "total_ms render_ms".
time_view() {
  curl -fsS -D "$work/h" -o /dev/null -w '%{time_total}\n' "$(url "$@")" > "$work/t"
  printf '%.1f %s\n' "$(echo "$(cat "$work/t") * 1000" | bc -l)" \
    "$(grep -i '^x-voxel-render-ms' "$work/h" | cut -d' ' -f2 | tr -d '\r')"
}
decodes() { curl -fsS "http://127.0.0.1:$port/metrics" | awk '$1 == "voxel_tile_png_decodes_total" {print $2}'; }

builds=("$build")
[[ -n "$base" ]] && builds+=("$base")
declare -A results  # "build|view|cold|warm" -> list of "total render"
for ((r = 1; r <= rounds; ++r)); do
  for b in "${builds[@]}"; do
    start_server "$b"
    for i in "${!views[@]}"; do
      read -r -a v <<< "${views[$i]}"
      results["$b|$i|cold"]+="$(time_view "${v[@]}");"
    done
    d="$(decodes)"
    results["$b|decodes"]+="${d:-n/a} "
    for i in "${!views[@]}"; do
      read -r -a v <<< "${views[$i]}"
      results["$b|$i|warm"]+="$(time_view "${v[@]}");"
    done
    stop_server
  done
done

# median FIELD LIST: the median of field 1 (total) or 2 (render) of "a b;a b;..."
median() { tr ';' '\n' <<< "$2" | awk -v f="$1" 'NF {print $f}' | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
for b in "${builds[@]}"; do
  [[ "$b" == "$build" ]] && name="$build" || name="base $b"
  echo "== $name: 1280x720 fast PNG over 8192^2, $rounds fresh servers, medians (ms: curl total / render)"
  printf '  %-16s %18s %18s %8s\n' "view" "fresh server" "warm" "ratio"
  for i in "${!views[@]}"; do
    ct=$(median 1 "${results["$b|$i|cold"]}") cr=$(median 2 "${results["$b|$i|cold"]}")
    wt=$(median 1 "${results["$b|$i|warm"]}") wr=$(median 2 "${results["$b|$i|warm"]}")
    printf '  %-16s %8s / %-7s %8s / %-7s %8.2f\n' "${labels[$i]}" "$ct" "$cr" "$wt" "$wr" "$(echo "$ct / $wt" | bc -l)"
  done
  echo "  PNG tiles decoded by each fresh server's cold views: ${results["$b|decodes"]}"
done
echo "(targets, issue 27: first view <= 40 ms, unseen parts <= 25 ms; load $(cut -d' ' -f1-3 /proc/loadavg))"
