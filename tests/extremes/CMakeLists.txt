# Cross-component numerical extremes (ctest label `extremes`): DEMs made with GDAL, ingested with
# voxel_ingest, rendered through the dataset. The renderer's own extremes are in tests/renderer.
add_executable(cross_extremes_test
  hillshade_extremes_test.cpp
  geographic_extremes_test.cpp
  dataset_extremes_test.cpp
)
target_link_libraries(cross_extremes_test PRIVATE voxel_ingest voxel_renderer voxel_test_support GTest::gtest_main)
target_include_directories(cross_extremes_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
gtest_discover_tests(cross_extremes_test PROPERTIES LABELS "extremes" DISCOVERY_TIMEOUT 60)
