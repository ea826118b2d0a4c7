# cpp-httplib service: request parsing, limits, caching, metrics, the web viewer.
add_library(voxel_server src/cli_serve.cpp)
target_include_directories(voxel_server PUBLIC include)
target_link_libraries(voxel_server PUBLIC voxel_renderer voxel_config CLI11::CLI11)
