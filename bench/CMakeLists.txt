# The team's benchmark room (built only with VOXEL_BENCHMARKS=ON): the speed/accuracy suite as a
# library and the voxel-bench program, the Google Benchmark targets and the benchmark scripts.
# Designated initializers leave fields at their defaults on purpose (tests/CMakeLists.txt says why).
add_compile_options(-Wno-missing-field-initializers)
file(GLOB VOXEL_BENCH_SUITE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
list(REMOVE_ITEM VOXEL_BENCH_SUITE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/bench_png_main.cpp)
add_library(voxel_bench STATIC ${VOXEL_BENCH_SUITE_SOURCES} cli_bench.cpp)
target_include_directories(voxel_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxel_bench PUBLIC voxel_view_flags voxel_renderer voxel_ingest)

add_executable(voxel-bench bench_main.cpp)
target_link_libraries(voxel-bench PRIVATE voxel_bench)

find_package(benchmark REQUIRED)
# `build/bench/render_bench` prints ms per frame per preset and size (Google Benchmark).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE voxel_renderer benchmark::benchmark)
target_include_directories(render_bench PRIVATE ${VOXEL_SOURCE_DIR}/tests/support)
set(VOXEL_SHARED_DATA "${VOXEL_SOURCE_DIR}/../shared/data" CACHE PATH "shared test data folder")
target_compile_definitions(render_bench PRIVATE VOXEL_SHARED_DATA="${VOXEL_SHARED_DATA}")

# voxel_bench_png: PNG encoding settings on their own (bench/scripts/bench_server.sh runs it).
if(TARGET voxel_server_test_support)
  add_executable(voxel_bench_png bench_png_main.cpp)
  target_link_libraries(voxel_bench_png PRIVATE voxel_server_test_support)
  target_include_directories(voxel_bench_png PRIVATE ${VOXEL_SOURCE_DIR}/tests/server)
endif()
if(TARGET cli_test)
  add_dependencies(cli_test voxel-bench)
endif()
# voxel_bench_dataset: the synthetic datasets and their tile stores for bench/scripts/bench_server.sh.
add_executable(voxel_bench_dataset synthetic_dataset_main.cpp)
target_link_libraries(voxel_bench_dataset PRIVATE voxel_bench)
