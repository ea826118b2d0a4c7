set(RENDERER_TESTS
  camera_test.cpp
  analytic_scene_test.cpp
  extremes_test.cpp
  bad_input_test.cpp
  dataset_test.cpp
  quality_test.cpp
  cli_test.cpp
  golden_test.cpp
)
foreach(src ${RENDERER_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE voxel_renderer voxel_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
  set(labels renderer)
  if(name STREQUAL "extremes_test")
    list(APPEND labels extremes)
  endif()
  # The list separator must be escaped, or gtest_discover_tests (CMake 3.25) drops all labels
  # but the first.
  string(REPLACE ";" "\\;" labels "${labels}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endforeach()
add_dependencies(cli_test voxel)
