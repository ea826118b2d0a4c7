#!/usr/bin/env bash
# Soak (issue 11): `voxel serve` under mixed traffic for MINUTES (default 10): fast, balanced and
# reference renders, flyover ZIPs, bad requests (4xx), clients that hang up mid-response, slow
# header senders. Every minute it prints the server's RSS (and the tile cache's share of it), open
# descriptors and threads, and per class the request count, statuses and latency percentiles
# (curl's time_total).
# Usage: bash scripts/soak.sh [MINUTES]      BUILD_DIR=build (needs voxel, voxel_test_make_dataset)
# Exit status 1 when a request got a status outside its class's expected ones, or the server died.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/serve_port.sh
MINUTES=${1:-10}
BUILD=${BUILD_DIR:-build}
VOXEL=$BUILD/app/voxel
MAKE_DS=$BUILD/tests/server/voxel_test_make_dataset
[ -x "$VOXEL" ] && [ -x "$MAKE_DS" ] || { echo "soak: build $VOXEL and $MAKE_DS first"; exit 1; }

WORK=$(mktemp -d /tmp/voxel_soak.XXXXXX)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  [ -n "${SERVER:-}" ] && kill "$SERVER" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT

mkdir -p "$WORK/datasets"
"$MAKE_DS" "$WORK/datasets/hills"
if ! "$VOXEL" ingest data/rmnp_dem.tif --imagery data/rmnp_rgb.tif --out "$WORK/datasets/rmnp" >/dev/null 2>&1; then
  echo "soak: ingest of data/rmnp_dem.tif failed; soaking on the generated dataset only"
fi
cat >"$WORK/serve.json" <<EOF
{"bind": "127.0.0.1", "port": 0, "datasets": "$WORK/datasets", "log_level": "warn", "threads": 16,
 "render_threads": 2, "limits": {"max_concurrent_renders": 2, "max_queued_renders": 4}}
EOF
"$VOXEL" serve --config "$WORK/serve.json" >"$WORK/serve.out" 2>"$WORK/serve.err" &
SERVER=$!
PORT=$(serve_port "$WORK/serve.out") || { echo "soak: voxel serve did not start"; cat "$WORK/serve.err"; exit 1; }
URL=http://127.0.0.1:$PORT
DS=hills
[ -d "$WORK/datasets/rmnp" ] && DS=rmnp
echo "soak: voxel serve pid $SERVER on $URL, dataset $DS, $MINUTES min"

LOG=$WORK/requests.log  # epoch_seconds class status seconds
# One client: repeats a curl in a loop, logging each result. $1 class, $2 expected statuses
# (regex), rest: curl arguments.
client() {
  local class=$1 expect=$2
  shift 2
  while true; do
    local out
    out=$(curl -s -o /dev/null -w '%{http_code} %{time_total}' "$@" 2>/dev/null) || true
    [ -n "$out" ] || out="000 0"
    echo "$(date +%s) $class $out" >>"$LOG"
    if ! [[ ${out%% *} =~ ^($expect)$ ]]; then echo "$(date +%s) $class $out" >>"$WORK/unexpected.log"; fi
  done
}
CAM="dataset=$DS&x=150&y=150&alt=3000&heading=30&pitch=-15&distance=1000"
[ "$DS" = hills ] && CAM="dataset=hills&x=150&y=190&alt=150&pitch=-20&distance=300"
SPEC='{"frame_count": 8, "render": {"width": 160, "height": 120, "quality": "fast", "distance": 300},
 "keyframes": [{"t": 0, "x": 150, "y": 150, "alt": 3000, "pitch": -10}, {"t": 1, "x": 150, "y": 60, "alt": 3100, "pitch": -10}]}'
[ "$DS" = hills ] && SPEC='{"frame_count": 8, "render": {"width": 160, "height": 120, "quality": "fast", "distance": 300},
 "keyframes": [{"t": 0, "x": 150, "y": 190, "alt": 150, "pitch": -10}, {"t": 1, "x": 150, "y": 120, "alt": 160, "pitch": -10}]}'

client fast '200|503' --max-time 30 "$URL/v1/render?$CAM&width=640&height=360&quality=fast" & PIDS+=($!)
client fast '200|503' --max-time 30 "$URL/v1/render?$CAM&width=1280&height=720&quality=fast" & PIDS+=($!)
client balanced '200|503' --max-time 30 "$URL/v1/render?$CAM&width=960&height=540&quality=balanced" & PIDS+=($!)
client reference '200|503' --max-time 60 "$URL/v1/render?$CAM&width=160&height=90&quality=reference" & PIDS+=($!)
client flyover '200|503' --max-time 60 -X POST -H 'Content-Type: application/json' --data "$SPEC" "$URL/v1/flyover?dataset=$DS" & PIDS+=($!)
client bad '400|404|413' --max-time 10 "$URL/v1/render?dataset=$DS&x=nan&y=1&alt=1" & PIDS+=($!)
client bad '400|404|413' --max-time 10 "$URL/v1/render?dataset=nope&x=1&y=1&alt=1" & PIDS+=($!)
client bad '400|404|413' --max-time 10 "$URL/v1/render?$CAM&width=100000" & PIDS+=($!)
# Hang-ups: curl gives up after 50 ms, mid-render or mid-stream (000 = the client's own timeout).
client hangup '000|200|503' --max-time 0.05 "$URL/v1/render?$CAM&width=1280&height=720&quality=balanced" & PIDS+=($!)
client hangup '000|200|503' --max-time 0.2 -X POST -H 'Content-Type: application/json' --data "$SPEC" "$URL/v1/flyover?dataset=$DS" & PIDS+=($!)
client health '200' --max-time 5 "$URL/healthz" & PIDS+=($!)
# Slow header senders: a new one every 2 s that trickles its head and is cut by the server.
( while true; do
    ( exec 3<>"/dev/tcp/127.0.0.1/$PORT" || exit 0
      printf 'GET /healthz HTTP/1.1\r\nHost: x\r\n' >&3
      for _ in $(seq 20); do printf 'X' >&3 2>/dev/null || break; sleep 0.5; done
      exec 3>&- ) 2>/dev/null &
    sleep 2
  done ) & PIDS+=($!)

stats() {  # $1 window start, $2 window end: per class, count, statuses and latency percentiles
  local c
  for c in fast balanced reference flyover bad hangup health; do
    awk -v a="$1" -v b="$2" -v c="$c" '$1 >= a && $1 < b && $2 == c { print $4 }' "$LOG" | sort -n >"$WORK/times"
    local n
    n=$(wc -l <"$WORK/times")
    [ "$n" -gt 0 ] || continue
    pick() { sed -n "$(( ($1 * n + 99) / 100 > 0 ? ($1 * n + 99) / 100 : 1 ))p" "$WORK/times"; }
    codes=$(awk -v a="$1" -v b="$2" -v c="$c" '$1 >= a && $1 < b && $2 == c { print $3 }' "$LOG" | sort | uniq -c |
            awk '{ printf "%s:%s ", $2, $1 }')
    printf "  %-9s n=%-5d p50=%.3f p95=%.3f p99=%.3f max=%.3f s  %s\n" "$c" "$n" "$(pick 50)" "$(pick 95)" "$(pick 99)" \
      "$(tail -1 "$WORK/times")" "$codes"
  done
}

touch "$LOG" "$WORK/unexpected.log"
t0=$(date +%s)
for minute in $(seq "$MINUTES"); do
  start=$(date +%s)
  wait_s=$((t0 + minute * 60 - start))
  [ "$wait_s" -le 0 ] || sleep "$wait_s"
  end=$(date +%s)
  kill -0 "$SERVER" 2>/dev/null || { echo "soak: the server died"; tail -20 "$WORK/serve.err"; exit 1; }
  rss=$(awk '/VmRSS/ {print $2}' /proc/$SERVER/status)
  threads=$(awk '/Threads/ {print $2}' /proc/$SERVER/status)
  fds=$(ls /proc/$SERVER/fd | wc -l)
  cache=$(curl -s --max-time 5 "$URL/metrics" | awk '$1 == "voxel_tile_cache_bytes" { printf "%.1f", $2 / 1048576 }')
  echo "minute $minute: rss=$((rss / 1024)) MiB (tile cache ${cache:-?} MiB) fds=$fds threads=$threads"
  stats $((end - 60)) "$end"
done
unexpected=$(wc -l <"$WORK/unexpected.log" 2>/dev/null || echo 0)
echo "soak: $(wc -l <"$LOG") requests, $unexpected with an unexpected status"
[ "$unexpected" = 0 ] || { head -20 "$WORK/unexpected.log"; exit 1; }
