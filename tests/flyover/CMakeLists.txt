# Flyover tests: paths, spec errors, plans, frames/ZIP output, geographic paths, the CLI.
add_executable(test_flyover
  path_test.cpp
  spec_errors_test.cpp
  plan_test.cpp
  output_test.cpp
  geographic_test.cpp
  cli_test.cpp
  shipped_specs_test.cpp
  default_view_test.cpp
  video_test.cpp
  orbit_test.cpp
  scene_test.cpp
  frame_warnings_test.cpp
  frames_pose_test.cpp
)
target_link_libraries(test_flyover PRIVATE voxel_flyover voxel_ingest voxel_geographiclib
  GTest::gtest_main voxel_test_support)
add_dependencies(test_flyover voxel)  # cli_test runs the real executable
gtest_discover_tests(test_flyover PROPERTIES LABELS "flyover" DISCOVERY_TIMEOUT 60)

# Numeric extremes get their own executable so they carry the "extremes" label too.
add_executable(test_flyover_extremes extremes_test.cpp)
target_link_libraries(test_flyover_extremes PRIVATE voxel_flyover voxel_geographiclib GTest::gtest_main voxel_test_support)
# gtest_discover_tests (CMake 3.25) loses all but the first of several labels: add from the source.
gtest_add_tests(TARGET test_flyover_extremes TEST_LIST test_flyover_extremes_tests)
set_tests_properties(${test_flyover_extremes_tests} PROPERTIES LABELS "flyover;extremes" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# The geographic tests ingest the real DEM once per build of voxel_ingest into this folder.
target_compile_definitions(test_flyover PRIVATE
  FLYOVER_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/dataset_cache"
  FLYOVER_INGEST_LIBRARY="$<TARGET_FILE:voxel_ingest>")

# Flyovers with overlays (issue 29) through `voxel flyover` and POST /v1/flyover (a real server on
# 127.0.0.1), and the overlays' font in both and in `voxel render`.
add_executable(overlay_frames_test overlay_frames_test.cpp)
target_link_libraries(overlay_frames_test PRIVATE voxel_server_test_support voxel_geographiclib GTest::gtest_main)
target_include_directories(overlay_frames_test PRIVATE ${VOXEL_SOURCE_DIR}/tests/server)
add_dependencies(overlay_frames_test voxel)
gtest_discover_tests(overlay_frames_test PROPERTIES LABELS "flyover" DISCOVERY_TIMEOUT 60)
