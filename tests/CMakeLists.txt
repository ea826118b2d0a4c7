find_package(GTest REQUIRED)
include(GoogleTest)
# Where the tests find the shared real data (skipped with a message when absent).
set(VOXEL_SHARED_DATA "${VOXEL_SOURCE_DIR}/../shared/data" CACHE PATH "shared test data folder")

add_library(voxel_test_support INTERFACE)
target_include_directories(voxel_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(voxel_test_support INTERFACE
  VOXEL_SHARED_DATA="${VOXEL_SHARED_DATA}"
  VOXEL_SOURCE_DIR="${VOXEL_SOURCE_DIR}"
  VOXEL_BINARY="$<TARGET_FILE:voxel>")

foreach(part core renderer codec ingest flyover server bench extremes docker install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
