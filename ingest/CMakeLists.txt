# GDAL/GeographicLib side: GeoTIFF DEM + imagery -> tiled dataset; georeferencing helpers.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # sha256 of the sources (libssl-dev)
add_library(voxel_ingest
  src/georef.cpp
  src/ingest.cpp
  src/ingest_stages.cpp
  src/ingest_trace.cpp
  src/partition.cpp
  src/gdal_util.cpp
  src/vrt_sources.cpp
  src/dem_reader.cpp
  src/grid_resolution.cpp
  src/vertical_unit.cpp
  src/work_dem.cpp
  src/void_fill.cpp
  src/enclosed_voids.cpp
  src/void_components.cpp
  src/pyramid_writer.cpp
  src/side_thread.cpp
  src/hillshade.cpp
  src/imagery.cpp
  src/imagery_bands.cpp
  src/colorize.cpp
  src/relief_colors.cpp
  src/ambient_occlusion.cpp
  src/periodic.cpp
  src/pyramid.cpp
  src/dataset_output.cpp
  src/dataset_writer.cpp
  src/sha256.cpp
  src/source_entry.cpp
)
target_include_directories(voxel_ingest PUBLIC include PRIVATE src)
# The shade's row loop vectorises only without errno (its square roots) and without trapping math
# (its max, which GCC otherwise keeps as a branch); neither changes a value, only FP flags and errno.
set_source_files_properties(src/hillshade.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
target_link_libraries(voxel_ingest
  PUBLIC voxel_renderer voxel_codec GDAL::GDAL voxel_geographiclib
  PRIVATE OpenSSL::Crypto)
# Named colour ramps (--relief-colors NAME) are found in the source tree when not installed.
target_compile_definitions(voxel_ingest PRIVATE VOXEL_RELIEF_SOURCE_DIR="${VOXEL_SOURCE_DIR}/config/relief")
voxel_package_library(voxel_ingest ingest)  # static + shared, exported as voxel::ingest (cmake/VoxelPackage.cmake)
