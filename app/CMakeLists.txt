# The `voxel` command: every CLI lives here; the libraries expose functions, app/ parses flags.
# camera_flags is shared with the benchmark suite (bench/), which has the same view flags.
add_library(voxel_view_flags STATIC camera_flags.cpp)
target_include_directories(voxel_view_flags PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxel_view_flags PUBLIC voxel_renderer CLI11::CLI11)

add_executable(voxel
  main.cpp
  cli_render.cpp
  cli_info.cpp
  cli_bench_adapter.cpp
  cli_ingest.cpp
  cli_flyover.cpp
  progress.cpp
  cli_serve.cpp
)
target_link_libraries(voxel PRIVATE voxel_view_flags voxel_renderer voxel_ingest voxel_flyover voxel_server
                      voxel_config voxel_codec voxel_geographiclib CLI11::CLI11 Threads::Threads)
