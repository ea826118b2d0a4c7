set(RENDERER_TESTS
  camera_test.cpp
  analytic_scene_test.cpp
  extremes_test.cpp
  bad_input_test.cpp
  dataset_test.cpp
  quality_test.cpp
  cli_test.cpp
  cli_scene_test.cpp
  cli_pose_test.cpp
  golden_test.cpp
  sweep_range_test.cpp
  tile_store_test.cpp
  dataset_links_test.cpp
  water_test.cpp
  curvature_test.cpp
  transpose_test.cpp
  sweep_simd_test.cpp
  strip_writer_test.cpp
  sweep_culling_test.cpp
  ray_oracle_test.cpp
  edge_test.cpp
  view_facts_test.cpp
  cli_warning_test.cpp
  tolerance_test.cpp
  budget_test.cpp
  tile_header_test.cpp
  pinned_view_test.cpp
)
foreach(src ${RENDERER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE voxel_renderer voxel_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
  if(name STREQUAL "extremes_test")
    # gtest_discover_tests (CMake 3.25) flattens a list-valued LABELS property and loses all but
    # the first label, so the extremes are added from the source and labelled here.
    gtest_add_tests(TARGET ${name} TEST_LIST extremes_tests)
    set_tests_properties(${extremes_tests} PROPERTIES LABELS "renderer;extremes"
                         SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS renderer DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
# transpose_test, sweep_simd_test, strip_writer_test and pinned_view_test check internal pieces of the renderer (renderer/src).
target_include_directories(transpose_test PRIVATE ${VOXEL_SOURCE_DIR}/renderer/src)
target_include_directories(sweep_simd_test PRIVATE ${VOXEL_SOURCE_DIR}/renderer/src)
target_include_directories(strip_writer_test PRIVATE ${VOXEL_SOURCE_DIR}/renderer/src)
target_include_directories(pinned_view_test PRIVATE ${VOXEL_SOURCE_DIR}/renderer/src)
# Tests that write datasets (ingest's DatasetWriter, or the ingest itself) or PNG maps (codec's write_png).
foreach(name bad_input_test dataset_test tile_store_test dataset_links_test cli_scene_test ray_oracle_test tile_header_test)
  target_link_libraries(${name} PRIVATE voxel_ingest)
endforeach()
foreach(name golden_test cli_test cli_warning_test cli_pose_test)
  target_link_libraries(${name} PRIVATE voxel_codec)
endforeach()
add_dependencies(cli_test voxel)
add_dependencies(cli_scene_test voxel)
add_dependencies(cli_warning_test voxel)
add_dependencies(cli_pose_test voxel)
# The man pages help2man makes beside the binary (app/CMakeLists.txt), one per subcommand.
add_executable(cli_man_test cli_man_test.cpp)
target_link_libraries(cli_man_test PRIVATE voxel_test_support GTest::gtest_main)
target_compile_definitions(cli_man_test PRIVATE VOXEL_MAN_DIR="${CMAKE_BINARY_DIR}/app")
if(VOXEL_HELP2MAN)
  target_compile_definitions(cli_man_test PRIVATE VOXEL_HAVE_HELP2MAN=1)
endif()
add_dependencies(cli_man_test voxel)
gtest_discover_tests(cli_man_test PROPERTIES LABELS renderer DISCOVERY_TIMEOUT 60)
# `voxel bench` execs voxel-bench, built only with VOXEL_BENCHMARKS (the sanitizer build has none).
if(VOXEL_BENCHMARKS)
  target_compile_definitions(cli_test PRIVATE VOXEL_HAVE_BENCH=1)
endif()
