#!/usr/bin/env bash
# The server on a 2 G-sample dataset (issue 27; not a ctest test, docs/scale.md). Datasets: the
# synthetic sine hills of voxel_bench_dataset (bench/bench_synthetic.hpp), written through
# DatasetWriter with the texel store as ingest writes it (--texel-store): SIDE^2 (default 46336^2,
# 2.15 G samples) and 8192^2, under $VOXEL_BENCH_DATA/bigserver, written once and reused. The
# synthetic is used instead of an ingest of the 2.27 G-sample mosaic because that ingest takes
# tens of minutes on a 2-core machine; its level-0 sample (i, j) is the same at every size, so one
# camera sees the same image over both datasets. Prints:
#   A. start: a fresh server's time to its listening line (and its CPU time by then), to /healthz, and its first
#      GET /v1/datasets/NAME of the big dataset (the dataset's opening);
#   B. the same random 1280x720 `fast` PNG views (one seed, cameras within the 8192^2 part that
#      both datasets share) over each dataset: p50 / p99 and the ratio (target p50 within 1.5x);
#   C. random views spread over each whole dataset with tile_cache_mb = BUDGET_MB (default 512):
#      p50 / p99 and the server's peak RSS (VmRSS sampled every 0.2 s) against the budget.
# Each part runs the two datasets interleaved on fresh servers, ROUNDS times (default 2).
# Time: writing the big dataset ~5-10 min on a quiet 2-core machine and ~30 GB of disk (PNG tiles
# ~7 GB, the texel store 8 bytes a sample with its pyramid, 23 GB), once; then ~1 minute a round.
# usage: [SIDE=46336] [BUDGET_MB=512] [DURATION=8] [ROUNDS=2] bench/scripts/bench_big_server.sh BUILD_DIR
set -euo pipefail
build="$(realpath "${1:?usage: bench_big_server.sh BUILD_DIR}")"
side="${SIDE:-46336}" budget="${BUDGET_MB:-512}" duration="${DURATION:-8}" rounds="${ROUNDS:-2}"
data="${VOXEL_BENCH_DATA:-/tmp/voxel-bench-data}/bigserver"
source "$(dirname "$0")/../../scripts/serve_port.sh"
work="$(mktemp -d /tmp/voxel-big-server-XXXXXX)"
server_pid="" sampler_pid=""
trap '[[ -n "$sampler_pid" ]] && kill "$sampler_pid" 2>/dev/null; [[ -n "$server_pid" ]] && kill "$server_pid" 2>/dev/null; rm -rf "$work"' EXIT
command -v wrk >/dev/null || { echo "bench_big_server: wrk is missing" >&2; exit 2; }

mkdir -p "$data"
small=syn8192 big="syn$side"
"$build/bench/voxel_bench_dataset" "$data/$small" 8192 --texel-store
"$build/bench/voxel_bench_dataset" "$data/$big" "$side" --texel-store
echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); big dataset $side^2 ($(echo "$side * $side / 1000000000" | bc -l | xargs printf '%.2f') G samples), $(du -sh "$data/$big" | cut -f1) on disk"

now() { date +%s.%N; }
ms_since() { awk -v a="$1" -v b="$(now)" 'BEGIN {printf "%.1f", (b - a) * 1000}'; }
start_server() {  # TILE_CACHE_MB: sets $port, $server_pid, $listen_ms
  echo "{\"bind\": \"127.0.0.1\", \"port\": 0, \"datasets\": \"$data\", \"log_level\": \"warn\", \"tile_cache_mb\": $1}" > "$work/serve.json"
  local t0
  t0=$(now)
  "$build/app/voxel" serve --config "$work/serve.json" > "$work/serve.out" 2> "$work/serve.err" &
  server_pid=$!
  port="$(serve_port "$work/serve.out" 0.005)" || { echo "server did not start"; cat "$work/serve.err"; exit 1; }
  listen_ms=$(ms_since "$t0")
  # CPU time so far (utime + stime, clock ticks): on a loaded machine the wall time is mostly waiting.
  listen_cpu_ms=$(awk -v hz="$(getconf CLK_TCK)" '{printf "%.0f", ($14 + $15) * 1000 / hz}' "/proc/$server_pid/stat")
  until curl -fs -o /dev/null "http://127.0.0.1:$port/healthz"; do sleep 0.005; done
  healthz_ms=$(ms_since "$t0")
}
stop_server() { kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; server_pid=""; }

cat > "$work/views.lua" <<'LUA'
-- Random cameras from a fixed seed: every run asks for the same views in the same order.
local name, side = os.getenv("VOXEL_DATASET"), tonumber(os.getenv("VOXEL_SIDE"))
function init(args) math.randomseed(tonumber(os.getenv("VOXEL_SEED"))) end
function request()
  local x, y = math.random(200, side - 200), math.random(200, side - 200)
  return wrk.format("GET", string.format("/v1/render?dataset=%s&x=%d&y=%d&alt=%d&alt_ref=agl&heading=%d" ..
    "&pitch=-8&width=1280&height=720&distance=1500&quality=fast&format=png", name, x, y,
    math.random(40, 200), math.random(0, 359)))
end
LUA
# run_views DATASET CAMERA_SIDE: a 2 s warm-up (another seed), then $duration s; prints "p50 p99 errors".
run_views() {
  VOXEL_DATASET=$1 VOXEL_SIDE=$2 VOXEL_SEED=7 wrk -t1 -c1 -d2s -s "$work/views.lua" "http://127.0.0.1:$port" > /dev/null
  VOXEL_DATASET=$1 VOXEL_SIDE=$2 VOXEL_SEED=42 wrk -t1 -c1 -d"${duration}s" --latency -s "$work/views.lua" \
    "http://127.0.0.1:$port" > "$work/wrk.txt"
  awk '/Latency Distribution/ {f = 1} f && / 50%/ {p50 = $2} f && / 99%/ {p99 = $2}
       /Non-2xx/ {e = $NF} END {print p50, p99, (e == "" ? 0 : e)}' "$work/wrk.txt"
}
to_ms() { awk -v v="$1" 'BEGIN {u = v; sub(/[0-9.]+/, "", u); n = v + 0; if (u == "us") n /= 1000; else if (u == "s") n *= 1000; printf "%.2f", n}'; }
sample_rss() {  # writes the peak VmRSS (KiB) of $server_pid to $work/rss until killed
  local peak=0 r
  while kill -0 "$server_pid" 2>/dev/null; do
    r=$(awk '/^VmRSS/ {print $2}' "/proc/$server_pid/status" 2>/dev/null || echo 0)
    ((r > peak)) && peak=$r && echo "$peak" > "$work/rss"
    sleep 0.2
  done
}

echo "== A. start: a fresh server over both datasets"
printf '  %-6s %14s %16s %12s %26s\n' "round" "listening ms" "its CPU ms" "healthz ms" "first GET /v1/datasets ms"
for ((r = 1; r <= rounds; ++r)); do
  start_server "$budget"
  open_ms=$(curl -fsS -o /dev/null -w '%{time_total}' "http://127.0.0.1:$port/v1/datasets/$big" | awk '{printf "%.1f", $1 * 1000}')
  printf '  %-6s %14s %16s %12s %26s\n' "$r" "$listen_ms" "$listen_cpu_ms" "$healthz_ms" "$open_ms"
  stop_server
done

echo "== B. the same random views (cameras within the shared 8192^2), 1 connection, ${duration} s, ms"
printf '  %-6s %-12s %9s %9s %7s\n' "round" "dataset" "p50" "p99" "non-2xx"
declare -A p50s
for ((r = 1; r <= rounds; ++r)); do
  for d in "$small" "$big"; do
    start_server "$budget"
    read -r p50 p99 errs < <(run_views "$d" 8192)
    p50s["$d"]+="$(to_ms "$p50") "
    printf '  %-6s %-12s %9s %9s %7s\n' "$r" "$d" "$(to_ms "$p50")" "$(to_ms "$p99")" "$errs"
    stop_server
  done
done
med() { tr ' ' '\n' <<< "$1" | awk 'NF' | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
echo "  p50 big / 8192^2: $(echo "$(med "${p50s[$big]}") / $(med "${p50s[$small]}")" | bc -l | xargs printf '%.2f') (target <= 1.5)"

echo "== C. random views over each whole dataset, tile_cache_mb $budget, 1 connection, ${duration} s"
printf '  %-6s %-12s %9s %9s %7s %14s %16s\n' "round" "dataset" "p50 ms" "p99 ms" "non-2xx" "peak RSS MiB" "cache bytes MiB"
for ((r = 1; r <= rounds; ++r)); do
  for d in "$small" "$big"; do
    [[ "$d" == "$small" ]] && s=8192 || s=$side
    start_server "$budget"
    echo 0 > "$work/rss"
    sample_rss & sampler_pid=$!
    read -r p50 p99 errs < <(run_views "$d" "$s")
    cache=$(curl -fsS "http://127.0.0.1:$port/metrics" | awk '$1 == "voxel_tile_cache_bytes" {printf "%.0f", $2 / 1048576}')
    stop_server
    wait "$sampler_pid" 2>/dev/null || true
    sampler_pid=""
    printf '  %-6s %-12s %9s %9s %7s %14s %16s\n' "$r" "$d" "$(to_ms "$p50")" "$(to_ms "$p99")" "$errs" \
      "$(( $(cat "$work/rss") / 1024 ))" "$cache"
  done
done
echo "(peak RSS counts the binary, the memory reserve (memory_reserve_mb, 64 MiB by default) and the"
echo " frames beside the tile cache; the store's pages are the page cache's, not the server's; load $(cut -d' ' -f1-3 /proc/loadavg))"
