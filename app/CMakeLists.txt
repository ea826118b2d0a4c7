add_executable(voxel main.cpp cli_render.cpp cli_info.cpp cli_bench.cpp camera_flags.cpp bench_suite.cpp)
target_link_libraries(voxel PRIVATE voxel_renderer voxel_ingest voxel_flyover voxel_server CLI11::CLI11)
