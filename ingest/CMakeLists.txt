# GDAL/GeographicLib side: GeoTIFF DEM + imagery -> tiled dataset; georeferencing helpers.
add_library(voxel_ingest
  src/cli_ingest.cpp
  src/georef.cpp
)
target_include_directories(voxel_ingest PUBLIC include)
target_link_libraries(voxel_ingest PUBLIC voxel_renderer CLI11::CLI11 GDAL::GDAL voxel_geographiclib)
