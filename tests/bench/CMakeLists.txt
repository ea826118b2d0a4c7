# The benchmark suite's machinery (bench/): error measures, Pareto front, docs block, errors.
if(VOXEL_BENCHMARKS)
  add_executable(bench_suite_test bench_suite_test.cpp)
  target_link_libraries(bench_suite_test PRIVATE voxel_bench voxel_test_support GTest::gtest_main)
  target_include_directories(bench_suite_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
  gtest_discover_tests(bench_suite_test PROPERTIES LABELS "bench" DISCOVERY_TIMEOUT 60)
endif()
