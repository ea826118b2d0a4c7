add_executable(voxel main.cpp cli_render.cpp cli_info.cpp cli_bench.cpp camera_flags.cpp bench_suite.cpp bench_common.cpp bench_scenes.cpp bench_trade.cpp bench_plot.cpp bench_docs.cpp bench_ingest.cpp bench_synthetic.cpp bench_scaling.cpp)
target_link_libraries(voxel PRIVATE voxel_renderer voxel_ingest voxel_flyover voxel_server CLI11::CLI11)
