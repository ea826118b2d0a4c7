# The voxel-space core: no GDAL, no HTTP, no file formats beyond PNG (and the dataset manifest).
add_library(voxel_renderer
  src/camera.cpp
  src/png.cpp
  src/tile_cache.cpp
  src/slot_file.cpp
  src/store_disk_budget.cpp
  src/tile_store.cpp
  src/texel_store.cpp
  src/texel_store_writer.cpp
  src/map_pair.cpp
  src/pyramid.cpp
  src/dataset.cpp
  src/dataset_file.cpp
  src/tile_failures.cpp
  src/quality.cpp
  src/budget.cpp
  src/frame_pace.cpp
  src/quality_json.cpp
  src/pose.cpp
  src/suggested_camera.cpp
  src/level_view.cpp
  src/sweep.cpp
  src/strip.cpp
  src/transpose.cpp
  src/texel.cpp
  src/reference.cpp
  src/render.cpp
  src/error_fields.cpp
  src/params.cpp
  src/cancel.cpp
)
target_include_directories(voxel_renderer PUBLIC include PRIVATE src)
target_link_libraries(voxel_renderer PUBLIC voxel_core nlohmann_json::nlohmann_json PRIVATE PNG::PNG Threads::Threads)
target_compile_definitions(voxel_renderer PUBLIC VOXEL_VERSION="${VOXEL_VERSION_STRING}")
# The sweep's thread_local scratch (strip.cpp, sweep_avx2.hpp, cancel.cpp) at %fs offsets, as under
# -fPIE, not through __tls_get_addr as PIC would have it (docs/performance.md, "PIC libraries").
# A few hundred bytes: within what glibc keeps for libraries loaded later (the Python module).
target_compile_options(voxel_renderer PRIVATE -ftls-model=initial-exec)
voxel_package_library(voxel_renderer render)  # static + shared, exported as voxel::render (cmake/VoxelPackage.cmake)
