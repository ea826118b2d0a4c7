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
# --alternate: one server, the normal mix throughout, the hostile share only in even minutes
# (clean, hostile, clean, ...): the two compared in one run on one loaded machine. Per minute a
# row: the load average, requests, statuses by class (2xx 4xx 5xx 000), those outside their
# request class, fast p50/p99, RSS, descriptors and hostile rounds held/broke; at the end the fast
# p99 over the hostile minutes / over the clean ones and the RSS slope (least squares, MiB a
# minute), both from minute 2 (the first is warm-up) when there are 3 minutes or more.
# Usage: bash scripts/soak.sh [--minutes N] [--only clean|hostile | --alternate]    (or: soak.sh N)
#        BUILD_DIR=build (needs voxel, voxel_test_make_dataset); /usr/bin/python3 for the hostile share
# Exit status 1 when a normal request got a status outside its class's expected ones, or the server died.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/serve_port.sh
MINUTES=10
ONLY=
ALTERNATE=
while [ $# -gt 0 ]; do
  case $1 in
    --minutes) MINUTES=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    --alternate) ALTERNATE=1; shift ;;
    [0-9]*) MINUTES=$1; shift ;;
    *) echo "soak: unknown argument $1 (--minutes N, --only clean|hostile, --alternate)"; exit 2 ;;
  esac
done
[ -z "$ALTERNATE" ] || [ -z "$ONLY" ] || { echo "soak: --alternate and --only exclude each other"; exit 2; }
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

# Starts `voxel serve`: sets SERVER (its pid), PORT and URL.
start_server() {
  "$VOXEL" serve --config "$WORK/serve.json" >"$WORK/serve.out" 2>"$WORK/serve.err" &
  SERVER=$!
  PORT=$(serve_port "$WORK/serve.out") || { echo "soak: voxel serve did not start"; cat "$WORK/serve.err"; exit 1; }
  URL=http://127.0.0.1:$PORT
}

# The normal mix against $URL (its clients' pids in PIDS), each result a line of $LOG.
start_normal_mix() {
  local port=$PORT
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
  start_server
  local port=$PORT
  echo "soak ($mode): voxel serve pid $SERVER on $URL, dataset $DS, $MINUTES min"
  start_normal_mix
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

# The fast class's p50 or p99 ($1) over the lines of $LOG in the windows of $2 ("start end" lines).
fast_pct_in() {
  awk 'NR == FNR { a[NR] = $1; b[NR] = $2; w = NR; next }
       $2 == "fast" { for (i = 1; i <= w; i++) if ($1 >= a[i] && $1 < b[i]) { print $4; break } }' "$2" "$LOG" |
    sort -n >"$WORK/times"
  local n
  n=$(wc -l <"$WORK/times")
  [ "$n" -gt 0 ] || { echo 0; return; }
  sed -n "$(( ($1 * n + 99) / 100 ))p" "$WORK/times"
}

# --alternate: one server; odd minutes the normal mix alone, even ones with scripts/attack.py
# beside it (started at the minute's start, killed at its end, so no hostile connection outlives
# its minute). A request is counted in the minute it ended in.
soak_alternate() {
  LOG=$WORK/alt.log UNEXPECTED=$WORK/alt.unexpected
  : >"$LOG"; : >"$UNEXPECTED"; : >"$WORK/alt.hostile"; : >"$WORK/clean.windows"; : >"$WORK/hostile.windows"
  : >"$WORK/alt.rss"
  start_server
  echo "soak (alternate): voxel serve pid $SERVER on $URL, dataset $DS, $MINUTES min, clean and hostile minutes in turn"
  start_normal_mix
  printf '%-6s %-7s %-5s %6s %-26s %5s %-15s %7s %4s %-11s\n' minute kind load requests "2xx/4xx/5xx/000" \
    "other" "fast p50/p99 s" "RSS MiB" fds "held/broke"
  local t0 minute start end wait_s kind attack rss fds
  t0=$(date +%s)
  for minute in $(seq "$MINUTES"); do
    kind=clean attack=
    if [ $((minute % 2)) -eq 0 ]; then
      kind=hostile
      /usr/bin/python3 scripts/attack.py --against "$PORT" --pid "$SERVER" --seconds 60 \
        --log "$WORK/alt.hostile" --dataset "$DS" & attack=$!
    fi
    start=$(date +%s)
    wait_s=$((t0 + minute * 60 - start))
    [ "$wait_s" -le 0 ] || sleep "$wait_s"
    end=$(date +%s)
    if [ -n "$attack" ]; then kill "$attack" 2>/dev/null || true; wait "$attack" 2>/dev/null || true; fi
    kill -0 "$SERVER" 2>/dev/null || { echo "soak: the server died"; tail -20 "$WORK/serve.err"; exit 1; }
    rss=$(( $(awk '/VmRSS/ {print $2}' /proc/$SERVER/status) / 1024 ))
    fds=$(ls /proc/$SERVER/fd | wc -l)
    echo "$minute $rss" >>"$WORK/alt.rss"
    echo "$((end - 60)) $end" >"$WORK/minute.window"
    # Minute 1 (warm-up: the first tiles read, the caches filled) is in neither pool of the ratio.
    [ "$minute" -eq 1 ] && [ "$MINUTES" -ge 3 ] || echo "$((end - 60)) $end" >>"$WORK/$kind.windows"
    local counts other held
    counts=$(awk -v a=$((end - 60)) -v b="$end" '$1 >= a && $1 < b { n++; c[substr($3, 1, 1)]++ }
      END { printf "%d %d/%d/%d/%d", n, c["2"], c["4"], c["5"], c["0"] }' "$LOG")
    other=$(awk -v a=$((end - 60)) -v b="$end" '$1 >= a && $1 < b' "$UNEXPECTED" | wc -l)
    held=-
    [ "$kind" = hostile ] && held=$(awk -v a=$((end - 60)) -v b="$end" '$1 >= a && $1 < b { n[$2]++ }
      END { printf "%d/%d", n["held"], n["BROKE"] }' "$WORK/alt.hostile")
    printf '%-6s %-7s %-5s %6s %-26s %5s %-15s %7s %4s %-11s\n' "$minute" "$kind" "$(cut -d' ' -f1 /proc/loadavg)" \
      "${counts%% *}" "${counts#* }" "$other" \
      "$(printf '%.3f/%.3f' "$(fast_pct_in 50 "$WORK/minute.window")" "$(fast_pct_in 99 "$WORK/minute.window")")" \
      "$rss" "$fds" "$held"
  done
  stop_all
  local c h
  c=$(fast_pct_in 99 "$WORK/clean.windows") h=$(fast_pct_in 99 "$WORK/hostile.windows")
  echo "summary (alternate): $(wc -l <"$LOG") requests, $(wc -l <"$UNEXPECTED") with a status outside their class"
  awk -v c="$c" -v h="$h" -v m="$MINUTES" 'BEGIN { printf "summary: fast p99 hostile minutes %.3f s / clean minutes %.3f s = %.2f (bound 2; %s)\n",
    h, c, (c > 0 ? h / c : 0), (m >= 3 ? "minute 1, the warm-up, left out" : "every minute") }'
  awk -v m="$MINUTES" 'NR > 1 || m < 3 { n++; sx += $1; sy += $2; sxx += $1 * $1; sxy += $1 * $2 }
    END { d = n * sxx - sx * sx; printf "summary: RSS slope %+.2f MiB/minute over minutes %d-%d\n",
          (d > 0 ? (n * sxy - sx * sy) / d : 0), (m < 3 ? 1 : 2), m }' "$WORK/alt.rss"
  grep BROKE "$WORK/alt.hostile" | cut -d' ' -f3- | cut -d: -f1 | sort | uniq -c | head -10 || true
  if [ -s "$UNEXPECTED" ]; then head -20 "$UNEXPECTED"; exit 1; fi
  exit 0
}

[ -z "$ALTERNATE" ] || soak_alternate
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
