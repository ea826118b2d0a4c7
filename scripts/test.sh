#!/usr/bin/env bash
# The test command: installs what is needed (Debian 12), configures, builds and runs every test.
# Usage: bash scripts/test.sh            (BUILD_DIR=build by default; VOXEL_SANITIZE=ON for ASan/UBSan)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
bash scripts/deps.sh
# Sources as clang-format makes them (.clang-format); a few seconds, before the long build.
bash scripts/check_format.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVOXEL_SANITIZE="${VOXEL_SANITIZE:-OFF}"
cmake --build "$BUILD_DIR" -j"$(nproc)"
cd "$BUILD_DIR"
ctest --output-on-failure -j"$(nproc)" --timeout 600
cd "$ROOT"

# Sanitizer pass (issue 11): a second build with ASan + UBSan (float-cast-overflow included, every
# report fatal, leaks too) runs every suite but those that check no code of ours under the
# sanitizers: the browser (Chromium drives the viewer), the OpenAPI linter, the docker files and the
# install tree. SANITIZE=0 skips it; SAN_BUILD_DIR=build-sanitize by default.
if [ "${SANITIZE:-1}" = 1 ]; then
  SAN_BUILD_DIR=${SAN_BUILD_DIR:-build-sanitize}
  cmake -S . -B "$SAN_BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVOXEL_SANITIZE=ON -DVOXEL_BENCHMARKS=OFF
  cmake --build "$SAN_BUILD_DIR" -j"$(nproc)"
  (cd "$SAN_BUILD_DIR" &&
   ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0 \
   LSAN_OPTIONS=suppressions="$ROOT/tests/sanitizer/lsan.supp" \
   UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
   ctest --output-on-failure -j"$(nproc)" --timeout 900 -LE '^(browser|openapi|docker|install)$')
fi

# Fuzzing (issue 11): every libFuzzer target for a few seconds (scripts/fuzz.sh; FUZZ_SECONDS=0 skips).
if [ "${FUZZ_SECONDS:-5}" != 0 ]; then
  bash scripts/fuzz.sh "${FUZZ_SECONDS:-5}"
fi
