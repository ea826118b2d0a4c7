# The installed C++ package (README, "C++ library"): public headers, every library both static and
# shared, voxelConfig.cmake with voxel::<name> (shared) and voxel::<name>_static, and voxel.pc.
# Each library's objects are compiled once, with PIC; the static archive the in-tree programs link
# and the shared library are both made from them (the shared one from $<TARGET_OBJECTS>).
include(CMakePackageConfigHelpers)
set(VOXEL_PACKAGE_TEMPLATES ${CMAKE_CURRENT_LIST_DIR})

set(VOXEL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/voxel)

# Installed include directories only: the source tree's include/ stays a build-tree path.
function(voxel_install_interface target)
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(wrapped "")
  foreach(d IN LISTS dirs)
    list(APPEND wrapped "$<BUILD_INTERFACE:${d}>")
  endforeach()
  list(APPEND wrapped "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${wrapped}")
endfunction()

# The libraries each CMakeLists.txt packages at its end (in its own directory, where its imported
# dependencies such as PkgConfig::FFMPEG are visible).
set(VOXEL_PACKAGED_LIBRARIES voxel_core voxel_renderer voxel_codec voxel_config voxel_ingest voxel_flyover
                             voxel_server voxel_overlay)

# voxel_X -> voxel_X_shared for the project's packaged libraries; other items unchanged.
function(voxel_shared_names out)
  set(mapped "")
  foreach(item IN LISTS ARGN)
    if(item IN_LIST VOXEL_PACKAGED_LIBRARIES)
      list(APPEND mapped ${item}_shared)
    else()
      list(APPEND mapped ${item})
    endif()
  endforeach()
  set(${out} "${mapped}" PARENT_SCOPE)
endfunction()

# voxel_package_library(voxel_renderer render): voxel_renderer (static, as before, now PIC) and
# voxel_renderer_shared (libvoxel_renderer.so from the same objects), exported as voxel::render_static
# and voxel::render.
function(voxel_package_library target name)
  # -fno-semantic-interposition: calls within a library stay direct and inlinable as under the
  # default -fPIE (what PIC still costs the sweep: docs/performance.md, "PIC libraries").
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name}_static)
  target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  voxel_install_interface(${target})

  get_target_property(all_deps ${target} LINK_LIBRARIES)
  get_target_property(interface_deps ${target} INTERFACE_LINK_LIBRARIES)
  set(public_deps "")
  foreach(item IN LISTS interface_deps)
    if(NOT item MATCHES "^\\$<LINK_ONLY:")
      list(APPEND public_deps ${item})
    endif()
  endforeach()
  set(private_deps ${all_deps})
  if(public_deps)
    list(REMOVE_ITEM private_deps ${public_deps})
  endif()
  voxel_shared_names(public_deps ${public_deps})
  voxel_shared_names(private_deps ${private_deps})

  set(shared ${target}_shared)
  add_library(${shared} SHARED $<TARGET_OBJECTS:${target}>)
  target_link_libraries(${shared} PUBLIC ${public_deps} PRIVATE ${private_deps})
  get_target_property(includes ${target} INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(definitions ${target} INTERFACE_COMPILE_DEFINITIONS)
  set_target_properties(${shared} PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${includes}"
    OUTPUT_NAME ${target}
    EXPORT_NAME ${name}
    # 0.x: any minor release may change the ABI (docs/design.md, "The C++ package").
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    # The libraries find each other beside themselves (a program's RUNPATH covers only its own needs).
    INSTALL_RPATH "$ORIGIN")
  if(definitions)
    set_target_properties(${shared} PROPERTIES INTERFACE_COMPILE_DEFINITIONS "${definitions}")
  endif()
  install(TARGETS ${target} ${shared} EXPORT voxelTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# After every library: the headers, the export and the package files.
function(voxel_install_package)
  # GeographicLib's include path and library (Debian ships no CMake package under a usual name).
  set_target_properties(voxel_geographiclib PROPERTIES EXPORT_NAME geographiclib)
  install(TARGETS voxel_geographiclib EXPORT voxelTargets)

  # The public headers: every library's include/voxel/<lib>/ (the contract, docs/design.md); src/
  # headers and test support stay out.
  foreach(dir core renderer codec config ingest flyover server overlay)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endforeach()

  install(EXPORT voxelTargets NAMESPACE voxel:: DESTINATION ${VOXEL_CMAKE_DIR})
  configure_package_config_file(${VOXEL_PACKAGE_TEMPLATES}/voxelConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/voxelConfig.cmake INSTALL_DESTINATION ${VOXEL_CMAKE_DIR})
  # 0.x: only the same minor version is compatible.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/voxelConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/voxelConfig.cmake ${PROJECT_BINARY_DIR}/voxelConfigVersion.cmake
          DESTINATION ${VOXEL_CMAKE_DIR})

  # pkg-config: voxel.pc (shared) and voxel-static.pc, the renderer with its encoders and core.
  configure_file(${VOXEL_PACKAGE_TEMPLATES}/voxel.pc.in ${PROJECT_BINARY_DIR}/voxel.pc @ONLY)
  configure_file(${VOXEL_PACKAGE_TEMPLATES}/voxel-static.pc.in ${PROJECT_BINARY_DIR}/voxel-static.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/voxel.pc ${PROJECT_BINARY_DIR}/voxel-static.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
