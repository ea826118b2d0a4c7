#!/usr/bin/env bash
# ctest entry: fetches GET /v1/openapi.json from a real `voxel serve` and runs `redocly lint` on it
# with the recommended rules (openapi_lint/redocly.yaml); fails on any error. Installs @redocly/cli
# with `npm ci` from the lock file when needed. Exits 77 (ctest: skipped) without node/npm/curl.
# usage: run_openapi_lint.sh VOXEL_BINARY
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/../../scripts/serve_port.sh"
for tool in node npm curl; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "skipped: $tool is not installed (scripts/deps.sh installs it)"
    exit 77
  fi
done
voxel="$(realpath "$1")"
work="$(mktemp -d /tmp/voxel-openapi-lint-XXXXXX)"
serve_pid=""
cleanup() {
  [[ -n "$serve_pid" ]] && kill "$serve_pid" 2>/dev/null && wait "$serve_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
cd "$here/openapi_lint"
if [[ ! -f node_modules/@redocly/cli/package.json ]]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
VOXEL_LOG_LEVEL=off "$voxel" serve --bind 127.0.0.1 --port 0 --datasets "" >"$work/serve.out" 2>&1 &
serve_pid=$!
port="$(serve_port "$work/serve.out")" || { echo "FAIL: voxel serve did not start"; cat "$work/serve.out"; exit 1; }
curl -sf "http://127.0.0.1:$port/v1/openapi.json" -o "$work/openapi.json"
# Node 20 prints a deprecation banner; the verdict is the exit status and the summary line.
NO_UPDATE_NOTIFIER=1 REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true \
  node node_modules/@redocly/cli/bin/cli.js lint --config redocly.yaml --format stylish "$work/openapi.json" 2>&1 |
  grep -v '^ *[║╔╚]' | tee "$work/lint.txt"
status=${PIPESTATUS[0]}
if [[ $status -ne 0 ]] || grep -qE '[1-9][0-9]* errors?' "$work/lint.txt"; then
  echo "FAIL: redocly lint reports errors (status $status)"
  exit 1
fi
echo "PASSED: redocly lint (recommended) with zero errors"
