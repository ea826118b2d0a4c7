# Ingest and georeferencing tests (GDAL builds the small DEMs; real DEMs from VOXEL_SHARED_DATA).
add_executable(test_ingest
  test_georef.cpp
  test_hillshade.cpp
  test_dataset.cpp
  test_bad_input.cpp
)
target_link_libraries(test_ingest PRIVATE voxel_ingest GTest::gtest_main voxel_test_support)
gtest_discover_tests(test_ingest PROPERTIES LABELS "ingest" DISCOVERY_TIMEOUT 60)
