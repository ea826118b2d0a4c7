# Benchmarks (not tests): `build/tests/bench/render_bench` prints ms per frame per preset and size.
if(VOXEL_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE voxel_renderer voxel_test_support benchmark::benchmark)
  target_include_directories(render_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
endif()

# The suite's machinery (app/bench_*.cpp compiled in): error measures, Pareto front, docs block, errors.
file(GLOB VOXEL_BENCH_SUITE_SOURCES ${VOXEL_SOURCE_DIR}/app/bench_*.cpp)
add_executable(bench_suite_test bench_suite_test.cpp ${VOXEL_BENCH_SUITE_SOURCES})
target_include_directories(bench_suite_test PRIVATE ${VOXEL_SOURCE_DIR}/app ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(bench_suite_test PRIVATE voxel_ingest voxel_renderer voxel_test_support GTest::gtest_main)
gtest_discover_tests(bench_suite_test PROPERTIES LABELS "bench" DISCOVERY_TIMEOUT 60)
