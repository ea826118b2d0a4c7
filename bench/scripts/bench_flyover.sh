#!/usr/bin/env bash
# Flyover benchmark: frames per second at 1280x720 for the `fast` and `balanced` qualities over a
# 300-frame flyover of a real map (Comanche C1W/D1 from the shared data; never committed).
# Not a ctest test: run it by hand on a quiet machine.
#
#   bench/scripts/bench_flyover.sh [path/to/voxel] [qualities...]
#
# Reports per quality: render fps (sum of render() times in frames.json), and wall fps of the
# whole `voxel flyover` run (render + PNG encoding + writing, everything a user waits for).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
voxel="${1:-$root/build-flyover/app/voxel}"
shift || true
qualities=("$@")
[ ${#qualities[@]} -gt 0 ] || qualities=(fast balanced)
data="${VOXEL_SHARED_DATA:-$root/../shared/data}/comanche"

[ -x "$voxel" ] || { echo "bench_flyover: no voxel executable at $voxel (build the 'voxel' target)" >&2; exit 2; }
if [ ! -f "$data/C1W.png" ] || [ ! -f "$data/D1.png" ]; then
  echo "bench_flyover: SKIPPED, Comanche maps not found in $data" >&2
  exit 0
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

for q in "${qualities[@]}"; do
  # The same 300-frame loop as config/flyover/comanche_loop.json, only the quality changes.
  jq --arg q "$q" '.render.quality = $q | .render.width = 1280 | .render.height = 720
                   | del(.fps) | .frame_count = 300 | .contact_sheet.count = 0' \
    "$root/config/flyover/comanche_loop.json" > "$work/spec_$q.json"
  start=$(date +%s.%N)
  "$voxel" flyover "$work/spec_$q.json" --map "$data/C1W.png:$data/D1.png" --out "$work/out_$q" > "$work/log_$q.txt"
  end=$(date +%s.%N)
  frames=$(jq '.frames | length' "$work/out_$q/frames.json")
  render_s=$(jq '[.frames[].render_ms] | add / 1000' "$work/out_$q/frames.json")
  wall_s=$(echo "$end - $start" | bc -l)
  printf '%-9s %4d frames 1280x720: render %6.1f fps (%.2f s), wall %6.1f fps (%.2f s)\n' \
    "$q" "$frames" "$(echo "$frames / $render_s" | bc -l)" "$render_s" \
    "$(echo "$frames / $wall_s" | bc -l)" "$wall_s"
done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
