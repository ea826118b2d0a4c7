#!/usr/bin/env bash
# Soak (issue 11, issue 31): `voxel serve` under mixed traffic for MINUTES (default 10): fast,
# balanced and reference renders, flyover ZIPs, bad requests (4xx), clients that hang up
# mid-response, slow header senders. Every minute it prints the server's RSS (and the tile cache's
# share of it), open descriptors and threads, and per class the request count, statuses and
# latency percentiles (curl's time_total).
# Two soaks of MINUTES each, on a fresh server each: a clean one (the mix above) and a hostile one
# (the same mix beside scripts/attack.py --against: smuggling attempts, slow bodies, Range floods,
# idle connections, each in a loop; their rounds per minute are printed too); then the fast class's
# p99 of both and their ratio (the bound is 2), the RSS of each soak's first and last minute.
# Usage: bash scripts/soak.sh [--minutes N] [--only clean|hostile]    (or: soak.sh N)
#        BUILD_DIR=build (needs voxel, voxel_test_make_dataset); /usr/bin/python3 for the hostile share
# Exit status 1 when a normal request got a status outside its class's expected ones, or the server died.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/serve_port.sh
MINUTES=10
ONLY=
while [ $# -gt 0 ]; do
  case $1 in
    --minutes) MINUTES=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    [0-9]*) MINUTES=$1; shift ;;
    *) echo "soak: unknown argument $1 (--minutes N, --only clean|hostile)"; exit 2 ;;
  esac
done
[[ $MINUTES =~ ^[0-9]+$ ]] && [ "$MINUTES" -ge 1 ] || { echo "soak: --minutes must be a whole number >= 1"; exit 2; }
case $ONLY in ''|clean|hostile) ;; *) echo "soak: --only must be clean or hostile"; exit 2 ;; esac
BUILD=${BUILD_DIR:-build}
VOXEL=$BUILD/app/voxel
MAKE_DS=$BUILD/tests/server/voxel_test_make_dataset
[ -x "$VOXEL" ] && [ -x "$MAKE_DS" ] || { echo "soak: build $VOXEL and $MAKE_DS first"; exit 1; }


WORK=$(mktemp -d /tmp/voxel_soak.XXXXXX)
PIDS=()
SERVER=
stop_all() {  # the clients and the server of the soak running
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  [ -n "$SERVER" ] && kill "$SERVER" 2>/dev/null || true
  wait 2>/dev/null || true
  PIDS=()
  SERVER=
}
cleanup() {
  stop_all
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
DS=hills
[ -d "$WORK/datasets/rmnp" ] && DS=rmnp
CAM="dataset=$DS&x=150&y=150&alt=3000&heading=30&pitch=-15&distance=1000"
[ "$DS" = hills ] && CAM="dataset=hills&x=150&y=190&alt=150&pitch=-20&distance=300"
SPEC='{"frame_count": 8, "render": {"width": 160, "height": 120, "quality": "fast", "distance": 300},
 "keyframes": [{"t": 0, "x": 150, "y": 150, "alt": 3000, "pitch": -10}, {"t": 1, "x": 150, "y": 60, "alt": 3100, "pitch": -10}]}'
[ "$DS" = hills ] && SPEC='{"frame_count": 8, "render": {"width": 160, "height": 120, "quality": "fast", "distance": 300},
 "keyframes": [{"t": 0, "x": 150, "y": 190, "alt": 150, "pitch": -10}, {"t": 1, "x": 150, "y": 120, "alt": 160, "pitch": -10}]}'

# One client: repeats a curl in a loop, logging each result to $LOG. $1 class, $2 expected
# statuses (regex), rest: curl arguments.
client() {
  local class=$1 expect=$2
  shift 2
  while true; do
    local out
    out=$(curl -s -o /dev/null -w '%{http_code} %{time_total}' "$@" 2>/dev/null) || true
    [ -n "$out" ] || out="000 0"
    echo "$(date +%s) $class $out" >>"$LOG"
    if ! [[ ${out%% *} =~ ^($expect)$ ]]; then echo "$(date +%s) $class $out" >>"$UNEXPECTED"; fi
  done
}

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

# p99 of the fast class over a whole soak's log ($1).
fast_p99() {
  awk '$2 == "fast" { print $4 }' "$1" | sort -n >"$WORK/times"
  local n
  n=$(wc -l <"$WORK/times")
  [ "$n" -gt 0 ] || { echo 0; return; }
  sed -n "$(( (99 * n + 99) / 100 ))p" "$WORK/times"
}

# One soak of MINUTES on a fresh server: $1 clean or hostile. Leaves $WORK/$1.log (requests),
# $WORK/$1.unexpected, $WORK/$1.rss (the RSS in MiB of each minute), $WORK/$1.hostile (rounds).
soak_once() {
  local mode=$1
  LOG=$WORK/$mode.log  # epoch_seconds class status seconds
  UNEXPECTED=$WORK/$mode.unexpected
  : >"$LOG"
  : >"$UNEXPECTED"
  : >"$WORK/$mode.rss"
  : >"$WORK/$mode.hostile"
  "$VOXEL" serve --config "$WORK/serve.json" >"$WORK/serve.out" 2>"$WORK/serve.err" &
  SERVER=$!
  local port
  port=$(serve_port "$WORK/serve.out") || { echo "soak: voxel serve did not start"; cat "$WORK/serve.err"; exit 1; }
  local URL=http://127.0.0.1:$port
  echo "soak ($mode): voxel serve pid $SERVER on $URL, dataset $DS, $MINUTES min"

  # Renders and flyovers: 200, or the overload answers with Retry-After (503 full, 504 the lane's
  # deadline_ms passed; docs/api.md).
  client fast '200|503|504' --max-time 30 "$URL/v1/render?$CAM&width=640&height=360&quality=fast" & PIDS+=($!)
  client fast '200|503|504' --max-time 30 "$URL/v1/render?$CAM&width=1280&height=720&quality=fast" & PIDS+=($!)
  client balanced '200|503|504' --max-time 30 "$URL/v1/render?$CAM&width=960&height=540&quality=balanced" & PIDS+=($!)
  client reference '200|503|504' --max-time 60 "$URL/v1/render?$CAM&width=160&height=90&quality=reference" & PIDS+=($!)
  client flyover '200|503|504' --max-time 60 -X POST -H 'Content-Type: application/json' --data "$SPEC" "$URL/v1/flyover?dataset=$DS" & PIDS+=($!)
  client bad '400|404|413' --max-time 10 "$URL/v1/render?dataset=$DS&x=nan&y=1&alt=1" & PIDS+=($!)
  client bad '400|404|413' --max-time 10 "$URL/v1/render?dataset=nope&x=1&y=1&alt=1" & PIDS+=($!)
  client bad '400|404|413' --max-time 10 "$URL/v1/render?$CAM&width=100000" & PIDS+=($!)
  # Hang-ups: curl gives up after 50 ms, mid-render or mid-stream (000 = the client's own timeout).
  client hangup '000|200|503|504' --max-time 0.05 "$URL/v1/render?$CAM&width=1280&height=720&quality=balanced" & PIDS+=($!)
  client hangup '000|200|503|504' --max-time 0.2 -X POST -H 'Content-Type: application/json' --data "$SPEC" "$URL/v1/flyover?dataset=$DS" & PIDS+=($!)
  client health '200' --max-time 5 "$URL/healthz" & PIDS+=($!)
  # Slow header senders: a new one every 2 s that trickles its head and is cut by the server.
  ( while true; do
      ( exec 3<>"/dev/tcp/127.0.0.1/$port" || exit 0
        printf 'GET /healthz HTTP/1.1\r\nHost: x\r\n' >&3
        for _ in $(seq 20); do printf 'X' >&3 2>/dev/null || break; sleep 0.5; done
        exec 3>&- ) 2>/dev/null &
      sleep 2
    done ) & PIDS+=($!)
  if [ "$mode" = hostile ]; then
    /usr/bin/python3 scripts/attack.py --against "$port" --pid "$SERVER" --seconds $((MINUTES * 60)) \
      --log "$WORK/$mode.hostile" --dataset "$DS" & PIDS+=($!)
  fi

  local t0 minute start end wait_s rss threads fds cache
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
    echo "$((rss / 1024))" >>"$WORK/$mode.rss"
    echo "minute $minute ($mode): rss=$((rss / 1024)) MiB (tile cache ${cache:-?} MiB) fds=$fds threads=$threads"
    stats $((end - 60)) "$end"
    if [ "$mode" = hostile ]; then
      awk -v a=$((end - 60)) -v b="$end" '$1 >= a && $1 < b { n[$2]++ }
        END { printf "  hostile   rounds: held %d, broke %d\n", n["held"], n["BROKE"] }' "$WORK/$mode.hostile"
    fi
  done
  stop_all
  echo "soak ($mode): $(wc -l <"$LOG") requests, $(wc -l <"$UNEXPECTED") with an unexpected status"
  if [ "$mode" = hostile ]; then
    echo "soak ($mode): hostile rounds that did not hold (the attack's own check, under the soak's load):"
    grep BROKE "$WORK/$mode.hostile" | cut -d' ' -f3- | cut -d: -f1 | sort | uniq -c | head -10 || true
  fi
}

modes="clean hostile"
[ -n "$ONLY" ] && modes=$ONLY
for m in $modes; do soak_once "$m"; done
status=0
for m in $modes; do
  echo "summary ($m): fast p99 $(fast_p99 "$WORK/$m.log") s; RSS first/last minute $(head -1 "$WORK/$m.rss")/$(tail -1 "$WORK/$m.rss") MiB; unexpected statuses $(wc -l <"$WORK/$m.unexpected")"
  if [ -s "$WORK/$m.unexpected" ]; then head -20 "$WORK/$m.unexpected"; status=1; fi
done
if [ "$modes" = "clean hostile" ]; then
  awk -v c="$(fast_p99 "$WORK/clean.log")" -v h="$(fast_p99 "$WORK/hostile.log")" \
    'BEGIN { printf "summary: fast p99 hostile / clean = %.2f (bound 2)\n", (c > 0 ? h / c : 0) }'
fi
exit $status
