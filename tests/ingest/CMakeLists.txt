# Ingest and georeferencing tests (GDAL builds the small DEMs; real DEMs from VOXEL_SHARED_DATA).
add_executable(test_ingest
  hillshade_test.cpp
  dataset_test.cpp
  bad_input_test.cpp
  periodic_test.cpp
  nodata_test.cpp
  relief_test.cpp
  ao_test.cpp
  bands_resampling_test.cpp
  pyramid_rule_test.cpp
  earth_radius_test.cpp
  vertical_unit_test.cpp
  fill_rule_test.cpp
  imagery_stretch_test.cpp
  resolution_test.cpp
  vrt_sources_test.cpp
  texel_store_test.cpp
)
target_link_libraries(test_ingest PRIVATE voxel_ingest GTest::gtest_main voxel_test_support)
gtest_discover_tests(test_ingest PROPERTIES LABELS "ingest" DISCOVERY_TIMEOUT 60)

# Domain edges: poles, 80N, the antimeridian, the lat/lon limits of GeoRef.
add_executable(test_ingest_extremes
  georef_test.cpp
  geographic_test.cpp
)
target_link_libraries(test_ingest_extremes PRIVATE voxel_ingest GTest::gtest_main voxel_test_support)
# gtest_discover_tests flattens a list-valued LABELS property (CMake 3.25), so these tests are
# added from the sources at configure time and labelled afterwards.
gtest_add_tests(TARGET test_ingest_extremes TEST_LIST ingest_extremes_tests)
set_tests_properties(${ingest_extremes_tests} PROPERTIES LABELS "ingest;extremes")

# The CLI tests run the real `voxel` executable (remote_input_test also a real nginx on 127.0.0.1).
add_executable(test_ingest_cli cli_test.cpp units_cli_test.cpp remote_input_test.cpp resolution_cli_test.cpp
  partition_test.cpp slurm_partition_test.cpp part_memory_test.cpp determinism_test.cpp ingest_trace_test.cpp)
target_link_libraries(test_ingest_cli PRIVATE voxel_ingest GTest::gtest_main voxel_test_support)
add_dependencies(test_ingest_cli voxel)
gtest_discover_tests(test_ingest_cli PROPERTIES LABELS "ingest" DISCOVERY_TIMEOUT 60)

# Not a test: measures mean vs max pyramid heights against the reference renderer (docs/ingest.md).
add_executable(measure_lod_height measure_lod_height.cpp)
target_link_libraries(measure_lod_height PRIVATE voxel_ingest)
