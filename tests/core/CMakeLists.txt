# The shared pieces (voxel/core/...).
add_executable(core_test core_test.cpp thread_pool_test.cpp block_pool_test.cpp look_at_test.cpp)
target_link_libraries(core_test PRIVATE voxel_core GTest::gtest_main)
gtest_discover_tests(core_test PROPERTIES LABELS core DISCOVERY_TIMEOUT 60)
