#!/usr/bin/env bash
# Benchmark of `voxel serve` (not a ctest test), printing every figure of issue 9:
#   A. 1280x720 `fast`, a new random camera per request over a 4096^2 dataset: PNG and JPEG p50
#      with 1 connection, JPEG requests/s with 4 connections (wrk, tiles warm in memory);
#   B. mixed load: 10 % `reference` 640x360 among `fast` 1280x720, 4 connections: fast p50/p99
#      and what happened to the reference ones after 2 s of the same mix uncounted (a fresh
#      server's first 0.5 s decode tiles: 160-350 ms renders; bench/scripts/mixed_load.py);
#   C. cold views on a freshly started server over a 16384^2 dataset: the first 1280x720 `fast`
#      view, then a view moved to a part the process has not seen yet (curl time_total), the
#      store's pages in the OS page cache (read by an earlier server, stopped);
#   D. two concurrent 1280x720 `balanced` requests with render_threads 1 against one alone.
# usage: bench/scripts/bench_server.sh BUILD_DIR [BASE_BUILD_DIR] [DURATION_S]
# With BASE_BUILD_DIR (another checkout's build, e.g. the previous commit) every part runs for
# both builds interleaved (new, base, new, base), each on its own freshly started server; formats
# a build does not know (the base has no JPEG) print "n/a".
# VOXEL_BENCH_PARTS=AB (any of A B C D) runs some parts only.
# Datasets: synthetic sine hills (voxel_bench_dataset) under $VOXEL_BENCH_DATA (default
# /tmp/voxel-bench-data), written once and reused; the 16384^2 one takes a few minutes the first time.
set -euo pipefail
build="$(realpath "${1:?usage: bench_server.sh BUILD_DIR [BASE_BUILD_DIR] [DURATION_S]}")"
base="${2:+$(realpath "$2")}"
duration="${3:-8}"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/../../scripts/serve_port.sh"
data="${VOXEL_BENCH_DATA:-/tmp/voxel-bench-data}"
work="$(mktemp -d /tmp/voxel-bench-XXXXXX)"
server_pid=""
trap '[[ -n "$server_pid" ]] && kill "$server_pid" 2>/dev/null; rm -rf "$work"' EXIT

mkdir -p "$data/d4096" "$data/d16384"
"$build/bench/voxel_bench_dataset" "$data/d4096/syn4096" 4096 --fill-store
"$build/bench/voxel_bench_dataset" "$data/d16384/syn16384" 16384 --fill-store
# The base build reads its own copy (tiles hard-linked, its own tile store filled by its own tool):
# builds whose store formats differ would otherwise rebuild each other's store files every round.
if [[ -n "$base" ]]; then
  for d in d4096/syn4096 d16384/syn16384; do
    copy="$data/base-${d%%/*}/${d#*/}"
    if [[ ! -f "$copy/manifest.json" ]]; then
      mkdir -p "$copy"
      for level in "$data/$d"/L*; do cp -al "$level" "$copy/"; done
      cp "$data/$d/manifest.json" "$copy/"
    fi
    "$base/bench/voxel_bench_dataset" "$copy" "${d##*syn}" --fill-store
  done
fi
data_of() { [[ "$1" == "$build" ]] && echo "$data/$2" || echo "$data/base-$2"; }

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"

# start_server BUILD DATASETS_DIR [EXTRA_JSON]: sets $port and $server_pid.
start_server() {
  local b="$1" dir="$2" extra="${3:-}"
  echo "{\"bind\": \"127.0.0.1\", \"port\": 0, \"datasets\": \"$dir\", \"log_level\": \"warn\", \"tile_cache_mb\": 2048 $extra}" > "$work/serve.json"
  "$b/app/voxel" serve --config "$work/serve.json" > "$work/serve.out" 2> "$work/serve.err" &
  server_pid=$!
  port="$(serve_port "$work/serve.out")" || { echo "server did not start"; cat "$work/serve.err"; exit 1; }
}
stop_server() { kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; server_pid=""; }

cat > "$work/random.lua" <<'LUA'
-- A new camera per request: position, heading and height over the dataset vary, so tiles change.
local fmt = os.getenv("VOXEL_FORMAT") or "png"
local name = os.getenv("VOXEL_DATASET") or "syn4096"
local side = tonumber(os.getenv("VOXEL_SIDE") or "4096")
local n = 0
function setup(thread) thread:set("id", math.random(1, 1e6)) end
function init(args) math.randomseed(id) end
function request()
  n = n + 1
  local x, y = math.random(200, side - 200), math.random(200, side - 200)
  local path = string.format("/v1/render?dataset=%s&x=%d&y=%d&alt=%d&alt_ref=agl&heading=%d&pitch=-8" ..
    "&width=1280&height=720&distance=1500&quality=fast&format=%s", name, x, y, math.random(40, 200),
    math.random(0, 359), fmt)
  return wrk.format("GET", path)
end
LUA

# run_wrk LABEL CONNECTIONS FORMAT: prints p50, p99, req/s and errors.
run_wrk() {
  local label="$1" conns="$2" fmt="$3" threads=$(( $2 < 2 ? $2 : 2 ))
  local code
  code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/v1/render?dataset=syn4096&x=2000&y=2000&alt=100&alt_ref=agl&width=64&height=36&quality=fast&format=$fmt")
  if [[ "$code" != 200 ]]; then printf "   %-34s n/a (format=%s answers %s)\n" "$label" "$fmt" "$code"; return; fi
  VOXEL_FORMAT=$fmt wrk -t"$threads" -c"$conns" -d2s -s "$work/random.lua" "http://127.0.0.1:$port" > /dev/null  # warm
  VOXEL_FORMAT=$fmt wrk -t"$threads" -c"$conns" -d"${duration}s" --latency -s "$work/random.lua" "http://127.0.0.1:$port" > "$work/wrk.txt"
  local p50 p99 rps errs
  p50="$(awk '/Latency Distribution/{f=1} f&&/ 50%/{print $2; exit}' "$work/wrk.txt")"
  p99="$(awk '/Latency Distribution/{f=1} f&&/ 99%/{print $2; exit}' "$work/wrk.txt")"
  rps="$(awk '/Requests\/sec/{print $2}' "$work/wrk.txt")"
  errs="$(grep -E 'Non-2xx|Socket errors' "$work/wrk.txt" | tr -s ' ' | tr '\n' ';' || true)"
  printf "   %-34s p50 %-8s p99 %-8s %8s req/s  %s\n" "$label" "$p50" "$p99" "$rps" "${errs:-no errors}"
}

one_view_headers() {
  curl -fsS -D - -o /dev/null "http://127.0.0.1:$port/v1/render?dataset=syn4096&x=1500&y=2100&alt=90&alt_ref=agl&heading=40&pitch=-8&width=1280&height=720&distance=1500&quality=fast&format=$1" \
    | grep -i -E "^x-voxel-(render|queue|encode)-ms" | tr -d '\r' | tr '\n' ' ' || true
}

parts="${VOXEL_BENCH_PARTS:-ABCD}"  # e.g. VOXEL_BENCH_PARTS=D runs part D only
builds=("$build")
[[ -n "$base" ]] && builds+=("$base")
name_of() { [[ "$1" == "$build" ]] && echo "new " || echo "base"; }

if [[ "$parts" == *A* ]]; then
echo "== A. 1280x720 fast, random camera per request, 4096^2 dataset, ${duration}s each"
for round in 1 2; do
  for b in "${builds[@]}"; do
    start_server "$b" "$(data_of "$b" d4096)"
    echo "  [$(name_of "$b") round $round]  one view: png: $(one_view_headers png)"
    run_wrk "$(name_of "$b") PNG  1 connection" 1 png
    run_wrk "$(name_of "$b") JPEG 1 connection" 1 jpeg
    run_wrk "$(name_of "$b") JPEG 4 connections" 4 jpeg
    stop_server
  done
done

fi
if [[ "$parts" == *B* ]]; then
echo "== B. mixed: 10 % reference 640x360 among fast 1280x720, 4 connections, ${duration}s after a 2 s warm-up"
for round in 1 2; do
  for b in "${builds[@]}"; do
    start_server "$b" "$(data_of "$b" d4096)"
    printf "  [%s round %d] " "$(name_of "$b")" "$round"
    python3 "$here/mixed_load.py" "$port" syn4096 4096 "$duration" 4 0.10 2  # 2 s warm-up, as in A
    stop_server
  done
done

fi
if [[ "$parts" == *C* ]]; then
echo "== C. cold views, freshly started server, 16384^2 dataset (tile store filled beforehand)"
cold_url() {
  echo "http://127.0.0.1:$port/v1/render?dataset=syn16384&x=$1&y=$2&alt=120&alt_ref=agl&heading=$3&pitch=-8&width=1280&height=720&distance=1500&quality=fast&format=png"
}
for round in 1 2 3; do
  for b in "${builds[@]}"; do
    # Different parts each round. The views' store pages are first read by a server that is then
    # stopped, so that each build's timed server starts with them in the OS page cache (the state
    # the store is for: a fresh process, tiles served by the page cache): the store files of two
    # copies of a 16384^2 dataset do not both fit this VM's page cache, and whichever copy was read
    # last would otherwise have the advantage.
    off=$(( round * 3000 ))
    start_server "$b" "$(data_of "$b" d16384)"
    curl -fsS -o /dev/null "$(cold_url $((1000 + off)) 2000 30)"
    curl -fsS -o /dev/null "$(cold_url $((1000 + off)) 9000 200)"
    stop_server
    start_server "$b" "$(data_of "$b" d16384)"
    first=$(curl -fsS -o /dev/null -w '%{time_total}' "$(cold_url $((1000 + off)) 2000 30)")
    moved=$(curl -fsS -o /dev/null -w '%{time_total}' "$(cold_url $((1000 + off)) 9000 200)")
    printf "  [%s round %d] first view %.1f ms, moved to an unseen part %.1f ms\n" "$(name_of "$b")" "$round" \
      "$(echo "$first * 1000" | bc -l)" "$(echo "$moved * 1000" | bc -l)"
    stop_server
  done
done

fi
if [[ "$parts" == *D* ]]; then
echo "== D. 1280x720 balanced, render_threads 1: one request, then two at once (median of 5)"
for b in "${builds[@]}"; do
  start_server "$b" "$(data_of "$b" d4096)" ', "render_threads": 1'
  url="http://127.0.0.1:$port/v1/render?dataset=syn4096&x=2000&y=2000&alt=100&alt_ref=agl&heading=10&pitch=-8&width=1280&height=720&distance=1500&quality=balanced&format=png"
  curl -fsS -o /dev/null "$url&fov=60"; curl -fsS -o /dev/null "$url&fov=61"  # warm tiles
  ones=(); twos=()
  for i in 1 2 3 4 5; do
    ones+=("$(curl -fsS -o /dev/null -w '%{time_total}' "$url&fov=$((70 + i))")")
    # Each curl times its own request (time_total: process start-up excluded); the pair took the
    # longer of the two, since both were sent at once.
    curl -fsS -o /dev/null -w '%{time_total}' "$url&fov=$((80 + i))" > "$work/t1" & c1=$!
    curl -fsS -o /dev/null -w '%{time_total}' "$url&fov=$((90 + i))" > "$work/t2" & c2=$!
    wait $c1 $c2
    twos+=("$(printf '%s\n%s\n' "$(cat "$work/t1")" "$(cat "$work/t2")" | sort -g | tail -1)")
  done
  one=$(printf '%s\n' "${ones[@]}" | sort -g | sed -n 3p)
  two=$(printf '%s\n' "${twos[@]}" | sort -g | sed -n 3p)
  printf "  [%s] one %.1f ms, two at once %.1f ms: ratio %.2f\n" "$(name_of "$b")" "$(echo "$one*1000" | bc -l)" \
    "$(echo "$two*1000" | bc -l)" "$(echo "$two / $one" | bc -l)"
  stop_server
done
fi
