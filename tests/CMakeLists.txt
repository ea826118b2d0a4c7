find_package(GTest REQUIRED)
# Test set-up names the fields it sets with designated initializers; the others keep their default
# member initializers on purpose, which GCC 12's -Wmissing-field-initializers reports anyway.
add_compile_options(-Wno-missing-field-initializers)
# The suites' own code is thin (set-up, loops of asserts) and CI builds it twice: -O1 in Release
# (the libraries under test keep -O3) and -O0 under the sanitizers (the libraries keep -O1) cut its
# compile time by a third and a half; what the tests time is library code.
if(VOXEL_SANITIZE)
  add_compile_options(-O0)
else()
  add_compile_options(-O1)
endif()
include(GoogleTest)
# Where the tests find the shared real data (skipped with a message when absent).
set(VOXEL_SHARED_DATA "${VOXEL_SOURCE_DIR}/../shared/data" CACHE PATH "shared test data folder")

add_library(voxel_test_support INTERFACE)
target_include_directories(voxel_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(voxel_test_support INTERFACE
  VOXEL_SHARED_DATA="${VOXEL_SHARED_DATA}"
  VOXEL_SOURCE_DIR="${VOXEL_SOURCE_DIR}"
  VOXEL_BINARY="$<TARGET_FILE:voxel>")

foreach(part core renderer codec ingest overlay flyover server bench extremes docker install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
