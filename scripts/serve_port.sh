# shellcheck shell=bash
# Sourced by the scripts that start `voxel serve` on port 0 (bench/scripts/, tests/server/,
# scripts/soak.sh, scripts/docs_images.sh):
#   source "$(dirname "$0")/.../scripts/serve_port.sh"
#   port="$(serve_port "$work/serve.out")" || { cat "$work/serve.err"; exit 1; }
# serve_port FILE prints the port of the first "listening on http://HOST:PORT" line that the
# server writes to FILE (its stdout), waiting up to 10 s for it; it fails, printing nothing, when
# the line does not come.
serve_port() {
  local port _
  for _ in $(seq 200); do
    port="$(grep -o -m1 'listening on http://[^ ]*:[0-9]*' "$1" 2>/dev/null | grep -o '[0-9]*$' || true)"
    [[ -n "$port" ]] && { echo "$port"; return 0; }
    sleep 0.05
  done
  return 1
}
