#!/usr/bin/env bash
# degrade (issue 28) under bench/scripts/mixed_load.py: the same mixed load (CONNECTIONS keep-alive
# clients, 10 % `reference` 640x360 among `fast` 1280x720) against `voxel serve` with one Comanche
# map pair, with "degrade": false and true, ROUNDS times interleaved (off, on, off, on), each on a
# freshly started server whose interactive lane is small enough (max_cost 2, 4 queued, 50 ms) for
# the load to fill it; prints mixed_load.py's line per run (p50/p99 of `fast`, the statuses: 503s)
# and the degraded count from /metrics, and the machine's load before and after.
# usage: bench/scripts/degrade_load.sh VOXEL_BINARY COLOR.png HEIGHT.png [SECONDS] [CONNECTIONS] [ROUNDS]
set -euo pipefail
voxel="$(realpath "${1:?usage: degrade_load.sh VOXEL_BINARY COLOR.png HEIGHT.png [SECONDS] [CONNECTIONS] [ROUNDS]}")"
color="$(realpath "$2")" height="$(realpath "$3")"
seconds="${4:-8}" conns="${5:-12}" rounds="${6:-2}"
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/../../scripts/serve_port.sh"
work="$(mktemp -d /tmp/voxel-degrade-XXXXXX)"
server_pid=""
trap '[[ -n "$server_pid" ]] && kill "$server_pid" 2>/dev/null; rm -rf "$work"' EXIT
echo "== machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for round in $(seq "$rounds"); do
  for degrade in false true; do
    cat > "$work/serve.json" <<JSON
{"bind": "127.0.0.1", "port": 0, "datasets": "", "log_level": "warn", "degrade": $degrade,
 "maps": [{"name": "comanche", "color": "$color", "height": "$height"}],
 "lanes": {"interactive": {"max_cost": 2, "max_queued": 4, "queue_wait_ms": 50, "deadline_ms": 2000}}}
JSON
    "$voxel" serve --config "$work/serve.json" > "$work/serve.out" 2> "$work/serve.err" &
    server_pid=$!
    port="$(serve_port "$work/serve.out")" || { cat "$work/serve.err"; exit 1; }
    echo -n "round $round, degrade $degrade: "
    python3 "$here/mixed_load.py" "$port" comanche 1024 "$seconds" "$conns" 0.1 1 | head -1
    echo "  $(curl -s "http://127.0.0.1:$port/metrics" | grep -E '^voxel_renders_(degraded|rejected)_total' | tr '\n' ' ')"
    kill "$server_pid"
    wait "$server_pid" 2>/dev/null || true
    server_pid=""
  done
done
echo "== load after: $(cut -d' ' -f1-3 /proc/loadavg)"
