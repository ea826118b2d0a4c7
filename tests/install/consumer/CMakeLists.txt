# A program outside the voxel tree, built against an installed prefix only (check_package.sh):
# cmake -S consumer -B B -DCMAKE_PREFIX_PATH=PREFIX. Each program twice: shared and static libraries.
cmake_minimum_required(VERSION 3.25)
project(voxel_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(voxel 0.1 REQUIRED)

# One view of a dataset to a PNG: the renderer and its encoders. Each source compiles once (an
# object library) and links twice.
add_library(render_view_objects OBJECT render_view.cpp)
target_link_libraries(render_view_objects voxel::render voxel::codec)
add_executable(render_view $<TARGET_OBJECTS:render_view_objects>)
target_link_libraries(render_view voxel::render voxel::codec)
add_executable(render_view_static $<TARGET_OBJECTS:render_view_objects>)
target_link_libraries(render_view_static voxel::render_static voxel::codec_static)

# A GeoTIFF DEM and its imagery to a dataset with voxel::ingest, opened by voxel::server.
add_library(ingest_dem_objects OBJECT ingest_dem.cpp)
target_link_libraries(ingest_dem_objects voxel::ingest voxel::flyover voxel::server)
add_executable(ingest_dem $<TARGET_OBJECTS:ingest_dem_objects>)
target_link_libraries(ingest_dem voxel::ingest voxel::flyover voxel::server)
add_executable(ingest_dem_static $<TARGET_OBJECTS:ingest_dem_objects>)
target_link_libraries(ingest_dem_static voxel::ingest_static voxel::flyover_static voxel::server_static)

# Two PNGs' pixels compared (read by the installed renderer's PNG reader).
add_executable(pixels_equal pixels_equal.cpp)
target_link_libraries(pixels_equal voxel::render)

# The README's five lines.
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example voxel::render voxel::codec)
