foreach(name overlay_test)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE voxel_overlay voxel_ingest voxel_renderer voxel_geographiclib voxel_test_support
                        GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS overlay DISCOVERY_TIMEOUT 60)
endforeach()
