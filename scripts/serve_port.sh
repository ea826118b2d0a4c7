# shellcheck shell=bash
# Sourced by the scripts that start `voxel serve` on port 0 (bench/scripts/, tests/server/,
# scripts/soak.sh, scripts/docs_images.sh):
#   source "$(dirname "$0")/.../scripts/serve_port.sh"
#   port="$(serve_port "$work/serve.out")" || { cat "$work/serve.err"; exit 1; }
# serve_port FILE [POLL_S] prints the port of the first "listening on http://HOST:PORT" line that
# the server writes to FILE (its stdout), looking every POLL_S seconds (default 0.05; a bench that
# times the start looks more often) for up to 10 s; it fails, printing nothing, when the line does
# not come.
serve_port() {
  local port _ poll="${2:-0.05}"
  for _ in $(seq "$(awk -v p="$poll" 'BEGIN {printf "%d", 10 / p}')"); do
    port="$(grep -o -m1 'listening on http://[^ ]*:[0-9]*' "$1" 2>/dev/null | grep -o '[0-9]*$' || true)"
    [[ -n "$port" ]] && { echo "$port"; return 0; }
    sleep "$poll"
  done
  return 1
}
