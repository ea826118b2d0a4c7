# The install tree on its own (cmake --install into a temporary prefix).
add_test(NAME install.prefix_renders_the_demo_view
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_BINARY_DIR} ${VOXEL_SOURCE_DIR} $<TARGET_FILE:voxel>)
set_tests_properties(install.prefix_renders_the_demo_view PROPERTIES LABELS install TIMEOUT 120)
# The C++ package: headers, libraries, CMake config and pkg-config, used by programs outside the tree.
add_test(NAME install.package_builds_outside_the_tree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_package.sh ${CMAKE_BINARY_DIR} ${VOXEL_SOURCE_DIR} $<TARGET_FILE:voxel>)
set_tests_properties(install.package_builds_outside_the_tree PROPERTIES LABELS install TIMEOUT 900)
