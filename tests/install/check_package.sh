#!/usr/bin/env bash
# The installed C++ package (README, "C++ library"): `cmake --install BUILD --prefix P` holds the
# public headers (exactly the include/ trees, each compiling on its own against P), the libraries
# static and shared, voxelConfig.cmake and voxel.pc; programs built OUTSIDE the tree against P
# (tests/install/consumer/: find_package(voxel), and g++ with pkg-config; shared and static) ingest
# the demo DEM, render a view and match `voxel render`'s pixels for the same camera.
# Usage: check_package.sh BUILD_DIR SOURCE_DIR BUILD_VOXEL_BINARY
set -euo pipefail
source "$(dirname "$0")/installed_prefix.sh" "$@"
expect_installed lib/libvoxel_renderer.a lib/libvoxel_renderer.so lib/libvoxel_core.a lib/libvoxel_core.so \
                 lib/libvoxel_ingest.so lib/libvoxel_flyover.so lib/libvoxel_server.so lib/libvoxel_codec.so \
                 lib/cmake/voxel/voxelConfig.cmake lib/cmake/voxel/voxelConfigVersion.cmake \
                 lib/cmake/voxel/voxelTargets.cmake lib/pkgconfig/voxel.pc lib/pkgconfig/voxel-static.pc

# The installed headers are the libraries' include/ trees, nothing more (no src/, no test support).
diff <(cd "$prefix/include" && find . -type f | sort) \
     <(cd "$src" && for d in core renderer codec config ingest flyover server overlay; do (cd $d/include && find . -type f); done | sort) ||
  { echo "FAIL: the installed headers are not exactly the public include/ trees"; fail=1; }
# Each one compiles on its own with the prefix as the only voxel include path.
cflags="-std=c++20 -fsyntax-only -I$prefix/include $(pkg-config --cflags nlohmann_json)"
if ! (cd "$prefix/include" && find voxel -name '*.hpp' | sort |
      xargs -P 2 -I{} sh -c "echo '#include <{}>' | c++ $cflags -x c++ - || { echo 'FAIL: {} does not compile alone'; exit 1; }"); then
  fail=1
fi

# find_package(voxel): the consumer project, configured with the prefix alone.
cmake -S "$src/tests/install/consumer" -B "$prefix/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE= >/dev/null   # -O0: the test checks linking and pixels, not speed
cmake --build "$prefix/consumer" -j 2 >/dev/null
# pkg-config: one g++ line each, shared (voxel.pc, RUNPATH to the prefix) and static (voxel-static.pc).
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
main="$src/tests/install/consumer/render_view.cpp"
g++ -std=c++20 "$main" $(pkg-config --cflags --libs voxel) -o "$prefix/pc_render_view"
g++ -std=c++20 "$main" $(pkg-config --cflags --libs voxel-static) -o "$prefix/pc_render_view_static"
for exe in consumer/render_view consumer/ingest_dem pc_render_view; do
  libs=$(ldd "$prefix/$exe")
  [[ "$libs" == *"libvoxel_renderer.so.0.1 => $prefix/lib/"* ]] ||
    { echo "FAIL: $exe does not load the prefix's shared libraries"; fail=1; }
done
for exe in consumer/render_view_static consumer/ingest_dem_static pc_render_view_static; do
  libs=$(ldd "$prefix/$exe")
  [[ "$libs" != *libvoxel_* ]] || { echo "FAIL: $exe loads a shared voxel library"; fail=1; }
done

cd "$prefix"   # nothing from the checkout but the demo DEM and the consumer's sources
mkdir datasets datasets_static
"$prefix/consumer/ingest_dem" "$src/data/rmnp_dem.tif" "$src/data/rmnp_rgb.tif" "$prefix/datasets" rmnp >/dev/null
"$prefix/consumer/ingest_dem_static" "$src/data/rmnp_dem.tif" "$src/data/rmnp_rgb.tif" "$prefix/datasets_static" rmnp >/dev/null
cmp -s datasets/rmnp/L0/height/0_0.png datasets_static/rmnp/L0/height/0_0.png ||
  { echo "FAIL: the shared and static ingest programs wrote different tiles"; fail=1; }
"$build_voxel" render --dataset "$prefix/datasets/rmnp" --x 75 --y 200 --alt 5000 --heading 0 --pitch -10 --fov 75 \
  --width 320 --height 180 --distance 300 --exaggeration 1.5 --curvature off --quality fast --out cli.png >/dev/null
for exe in consumer/render_view consumer/render_view_static pc_render_view pc_render_view_static; do
  "$prefix/$exe" "$prefix/datasets/rmnp" "$prefix/view.png"
  "$prefix/consumer/pixels_equal" "$prefix/view.png" cli.png ||
    { echo "FAIL: $exe's view differs from voxel render's"; fail=1; }
done
# The README's example renders the same dataset (a folder named rmnp in the working directory).
(cd "$prefix/datasets" && "$prefix/consumer/readme_example" && [[ -s view.png ]]) ||
  { echo "FAIL: the README's example did not write view.png"; fail=1; }
((fail == 0)) && echo "package ok: headers alone, find_package and pkg-config, shared and static, pixels equal"
exit $fail
