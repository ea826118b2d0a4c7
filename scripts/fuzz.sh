#!/usr/bin/env bash
# Fuzzing (issue 11): builds the libFuzzer targets with clang in build-fuzz (ASan + UBSan), replays
# the committed regression inputs, then runs each target for SECONDS (default 60) from its seed
# corpus (tests/fuzz/corpus/TARGET, copied, so runs never change the checkout).
# Usage: bash scripts/fuzz.sh [SECONDS]     FUZZ_BUILD_DIR=build-fuzz, FUZZ_TARGETS="a b" to pick.
# A crash stops the script; its input is in $FUZZ_BUILD_DIR/crashes/: add it to
# tests/fuzz/regressions/TARGET/ with the fix.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
DIR=${FUZZ_BUILD_DIR:-build-fuzz}
TARGETS=${FUZZ_TARGETS:-"fuzz_render_query fuzz_manifest fuzz_tile_png fuzz_flyover_spec fuzz_config fuzz_geotiff_ingest"}
command -v clang++ >/dev/null || { echo "fuzz: clang++ missing (scripts/deps.sh installs clang)"; exit 1; }
cmake -S . -B "$DIR" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Release \
  -DVOXEL_FUZZ=ON -DVOXEL_TESTS=OFF -DVOXEL_BENCHMARKS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$DIR" -j"$(nproc)" --target $TARGETS
mkdir -p "$DIR/crashes"
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in $TARGETS; do
  bin="$DIR/tests/fuzz/$t"
  if compgen -G "tests/fuzz/regressions/$t/*" >/dev/null; then
    "$bin" tests/fuzz/regressions/$t/* 2>"$DIR/$t.regressions.log" || { cat "$DIR/$t.regressions.log"; exit 1; }
  fi
  work="$DIR/corpus/$t"
  mkdir -p "$work"
  cp -n tests/fuzz/corpus/$t/* "$work"/ 2>/dev/null || true
  start=$(date +%s)
  if ! "$bin" "$work" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$DIR/crashes/$t-" -print_final_stats=1 >"$DIR/$t.log" 2>&1; then
    tail -40 "$DIR/$t.log"
    echo "fuzz: $t FOUND A CRASH (input in $DIR/crashes/)"
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$DIR/$t.log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$DIR/$t.log" | tail -1 || true)
  echo "fuzz: $t ran $(( $(date +%s) - start )) s, $runs inputs, $cov, no crash"
done
