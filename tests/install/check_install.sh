#!/usr/bin/env bash
# `cmake --install BUILD --prefix P` gives a self-contained voxel: the binary, its man page, the
# viewer, the default config and the docs, and P/bin/voxel ingests the demo DEM and renders the
# demo's RMNP view (scripts/demo.sh) without the source or build tree, byte for byte the view the
# build tree's binary renders from the same dataset.
# Usage: check_install.sh BUILD_DIR SOURCE_DIR BUILD_VOXEL_BINARY
set -euo pipefail
source "$(dirname "$0")/installed_prefix.sh" "$@"
expect_installed bin/voxel share/man/man1/voxel.1 share/man/man1/voxel-render.1 share/man/man1/voxel-info.1 \
                 share/man/man1/voxel-ingest.1 share/man/man1/voxel-flyover.1 share/man/man1/voxel-serve.1 \
                 share/voxel/web/index.html share/voxel/config/voxel.json \
                 share/doc/voxel/design.md share/doc/voxel/api.md share/voxel/relief/hypsometric.txt
[[ -e "$prefix/bin/voxel-bench" ]] && { echo "FAIL: the benchmark program is installed"; fail=1; }
if strings "$prefix/bin/voxel" | grep -q -e gnuplot -e 'accuracy.md'; then
  echo "FAIL: bin/voxel holds benchmark-suite code (gnuplot / docs rewriting)"; fail=1
fi
"$prefix/bin/voxel" --version | grep -q '^voxel .* (git ' || { echo "FAIL: --version"; fail=1; }
cd "$prefix"   # nothing from the checkout but the demo DEM
"$prefix/bin/voxel" ingest "$src/data/rmnp_dem.tif" --imagery "$src/data/rmnp_rgb.tif" --out "$prefix/rmnp" >/dev/null
"$prefix/bin/voxel" render --dataset "$prefix/rmnp" --x 75 --y 200 --alt 5000 --heading 0 --pitch -10 --fov 75 \
  --width 320 --height 180 --distance 300 --exaggeration 1.5 --quality fast --out "$prefix/view.png"
[[ -s "$prefix/view.png" ]] || { echo "FAIL: no view rendered"; fail=1; }
"$build_voxel" render --dataset "$prefix/rmnp" --x 75 --y 200 --alt 5000 --heading 0 --pitch -10 --fov 75 \
  --width 320 --height 180 --distance 300 --exaggeration 1.5 --quality fast --out "$prefix/build_view.png"
cmp -s "$prefix/view.png" "$prefix/build_view.png" ||
  { echo "FAIL: the installed binary's view differs from the build's ($build_voxel)"; fail=1; }
# A named colour ramp is found beside the installed program, not in the source tree.
VOXEL_RELIEF_DIR= "$prefix/bin/voxel" ingest "$src/data/rmnp_dem.tif" --color relief --relief-colors grey \
  --out "$prefix/rmnp_grey" >/dev/null || { echo "FAIL: named ramp not found from the install"; fail=1; }
((fail == 0)) && echo "install ok: $(ls "$prefix/bin") + man page, viewer, config, docs"
exit $fail
