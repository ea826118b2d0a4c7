cmake_minimum_required(VERSION 3.25)
project(voxel VERSION 0.1.0 LANGUAGES C CXX)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VOXEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VOXEL_BENCHMARKS "Build the Google Benchmark targets" ON)
option(VOXEL_TESTS "Build the GoogleTest suites" ON)
option(VOXEL_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)

add_compile_options(-Wall -Wextra)
# ccache (scripts/deps.sh installs it) makes rebuilds in several checkouts cheap.
find_program(VOXEL_CCACHE ccache)
if(VOXEL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # base_dir: paths relative to the checkout, so clones in other folders share the cache.
  set(VOXEL_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} ${VOXEL_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${VOXEL_LAUNCHER})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VOXEL_LAUNCHER})
endif()
if(VOXEL_NATIVE)
  add_compile_options(-march=native)
endif()
if(VOXEL_SANITIZE)
  # Every UB report is fatal (no recovery), float -> int overflow included; -O1 keeps the
  # sanitizer build and its test run within CI's time (scripts/test.sh runs it).
  set(VOXEL_SANITIZERS -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all)
  add_compile_options(${VOXEL_SANITIZERS} -fno-omit-frame-pointer -O1)
  add_link_options(${VOXEL_SANITIZERS})
endif()
option(VOXEL_FUZZ "Build the libFuzzer targets (needs clang: CC=clang CXX=clang++)" OFF)
if(VOXEL_FUZZ)
  # Coverage for libFuzzer and the sanitizers over every library the targets link; line tables
  # only (not -g): a crash's stack keeps its file:line at a fraction of the compile time.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -gline-tables-only -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GDAL REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
add_library(voxel_geographiclib INTERFACE)
target_include_directories(voxel_geographiclib INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(voxel_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
find_package(LibArchive REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

set(VOXEL_VERSION_STRING "${PROJECT_VERSION}")
set(VOXEL_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

include(cmake/VoxelPackage.cmake)
add_subdirectory(core)
add_subdirectory(renderer)
add_subdirectory(codec)
add_subdirectory(config)
add_subdirectory(ingest)
add_subdirectory(overlay)
add_subdirectory(flyover)
add_subdirectory(server)
add_subdirectory(app)

if(VOXEL_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)
if(VOXEL_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(VOXEL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# `cmake --install build --prefix P`: bin/voxel (app/), its man page, and beside them the viewer,
# the default configuration, the flyover examples and the documentation.
install(FILES server/web/index.html DESTINATION ${CMAKE_INSTALL_DATADIR}/voxel/web)
install(FILES config/voxel.json DESTINATION ${CMAKE_INSTALL_DATADIR}/voxel/config)
install(DIRECTORY config/flyover DESTINATION ${CMAKE_INSTALL_DATADIR}/voxel/config)
# Named colour ramps: voxel ingest --relief-colors NAME looks in <bin>/../share/voxel/relief.
install(DIRECTORY config/relief DESTINATION ${CMAKE_INSTALL_DATADIR}/voxel)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The C++ package: headers, static and shared libraries, CMake config and pkg-config files.
voxel_install_package()
