#!/usr/bin/env bash
# Instructions (callgrind's "Collected", every thread) of `voxel ingest` and of `gdaldem hillshade`
# on one DEM: a count of work that does not depend on the machine's load (docs/ingest.md). Slow
# (about 30x): give it a small input, e.g. the Longyearbyen DEM (the default).
# Valgrind 3.19 (Debian 12) stops at the rdtscp in libhwy's start-up (GDAL -> libjxl -> libhwy),
# so a preloaded shim replaces hwy::platform::TimerResolution, the function that runs it (the
# call goes through the PLT); the shim is built here with the system compiler.
# Usage: bench/scripts/ingest_instructions.sh [VOXEL_BINARY] [SCRATCH_DIR] [DEM] [-- INGEST OPTIONS...]
set -euo pipefail
bench=ingest_instructions
# shellcheck source=ingest_bench_setup.sh
source "$(dirname "$0")/ingest_bench_setup.sh" "${@:1:2}"
dem="${3:-$src}"
shift $(($# < 3 ? $# : 3))
[[ "${1:-}" == "--" ]] && shift
command -v valgrind >/dev/null || { echo "$bench: valgrind is missing" >&2; exit 2; }
cat > "$scratch/hwy_shim.cpp" <<'CPP'
namespace hwy::platform {
double TimerResolution() { return 1e-9; }  // seconds per tick; only libhwy's own timers read it
}
CPP
echo 'HWY_0 { global: _ZN3hwy8platform15TimerResolutionEv; };' > "$scratch/hwy.map"
c++ -O2 -shared -fPIC -Wl,--version-script="$scratch/hwy.map" "$scratch/hwy_shim.cpp" -o "$scratch/hwy_shim.so"
count() {
  LD_PRELOAD="$scratch/hwy_shim.so" valgrind --tool=callgrind --callgrind-out-file="$scratch/callgrind.$1" \
    "${@:2}" 2>&1 >/dev/null | awk '/Collected :/ {print $NF}'
}
rm -rf "$scratch/ds" "$scratch/hillshade.tif"
echo "ingest: $(count ingest "$voxel" ingest "$dem" --out "$scratch/ds" --force -q "$@") instructions"
echo "gdaldem hillshade: $(count gdaldem gdaldem hillshade -q "$dem" "$scratch/hillshade.tif") instructions"
echo "profiles: callgrind_annotate --inclusive=no $scratch/callgrind.ingest"
