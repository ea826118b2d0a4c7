#!/usr/bin/env bash
# Benchmark of `voxel serve` with wrk (not a ctest test): /v1/render at 640x480 and 1280x720
# `fast`, requests per second and latency p50/p99, and the PNG encoding time on its own.
# usage: bench/scripts/bench_server.sh BUILD_DIR [DURATION_S] [CONNECTIONS]
# Uses the Comanche map pair C1W/D1 from ../shared/data when present, else the generated dataset.
set -euo pipefail
build="$(realpath "${1:?usage: bench_server.sh BUILD_DIR [DURATION_S] [CONNECTIONS]}")"
duration="${2:-10}"
connections="${3:-2}"
src="$(cd "$(dirname "$0")/../.." && pwd)"
voxel="$build/app/voxel"
comanche="$src/../shared/data/comanche"
work="$(mktemp -d /tmp/voxel-bench-XXXXXX)"
trap 'kill "${server_pid:-0}" 2>/dev/null || true; rm -rf "$work"' EXIT

if [[ -f "$comanche/C1W.png" && -f "$comanche/D1.png" ]]; then
  name=comanche1
  cat > "$work/serve.json" <<JSON
{"bind": "127.0.0.1", "port": 0, "datasets": "", "log_level": "warn",
 "maps": [{"name": "comanche1", "color": "$comanche/C1W.png", "height": "$comanche/D1.png"}]}
JSON
  camera="x=512&y=800&alt=200&pitch=-10&distance=1000"
  png_args=("$comanche/C1W.png" "$comanche/D1.png")
else
  name=hills
  mkdir -p "$work/datasets"
  "$build/tests/server/voxel_test_make_dataset" "$work/datasets/hills"
  echo "{\"bind\": \"127.0.0.1\", \"port\": 0, \"datasets\": \"$work/datasets\", \"log_level\": \"warn\"}" > "$work/serve.json"
  camera="x=150&y=190&alt=150&pitch=-20&distance=1000"
  png_args=()
fi

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "== dataset: $name"
echo "== PNG encoding on its own (voxel_bench_png; server setting: $(grep -o '"png": {[^}]*}' "$src/config/voxel.json"))"
"$build/bench/voxel_bench_png" "${png_args[@]}"

"$voxel" serve --config "$work/serve.json" > "$work/serve.out" 2> "$work/serve.err" &
server_pid=$!
for _ in $(seq 100); do
  port="$(grep -o 'http://127.0.0.1:[0-9]*' "$work/serve.out" | cut -d: -f3 || true)"
  [[ -n "$port" ]] && break
  sleep 0.1
done
[[ -n "$port" ]] || { echo "server did not start"; cat "$work/serve.err"; exit 1; }

for size in 640x480 1280x720; do
  w="${size%x*}"; h="${size#*x}"
  url="http://127.0.0.1:$port/v1/render?dataset=$name&$camera&width=$w&height=$h&quality=fast"
  curl -fsS -o /dev/null "$url"  # warm the tile cache
  threads=$(( connections < 2 ? connections : 2 ))
  echo "== wrk: $size fast, $connections connections, $threads threads, ${duration}s"
  wrk -t"$threads" -c"$connections" -d"${duration}s" --latency "$url" | tee "$work/wrk.txt" | grep -E "Requests/sec|Non-2xx|Socket errors" || true
  p50="$(awk '/Latency Distribution/{f=1} f&&/ 50%/{print $2; exit}' "$work/wrk.txt")"
  p99="$(awk '/Latency Distribution/{f=1} f&&/ 99%/{print $2; exit}' "$work/wrk.txt")"
  echo "   latency p50 $p50   p99 $p99"
  curl -fsS -D - -o /dev/null "$url" | grep -i -E "^x-voxel-(render|encode)-ms" | tr -d '\r' | sed 's/^/   one request: /'
done
