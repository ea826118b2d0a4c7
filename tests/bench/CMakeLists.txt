# Benchmarks (not tests): `build/tests/bench/render_bench` prints ms per frame per preset and size.
if(VOXEL_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE voxel_renderer voxel_test_support benchmark::benchmark)
  target_include_directories(render_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
endif()

# The cross-component extremes suite (label `extremes`) lives in tests/extremes; tests/CMakeLists.txt
# does not list that folder yet, so it is added from here (harmless once it does: see its guard).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../extremes/CMakeLists.txt)
  add_subdirectory(../extremes ${CMAKE_CURRENT_BINARY_DIR}/extremes)
endif()
