# The `voxel` command: every CLI lives here; the libraries expose functions, app/ parses flags.
# camera_flags is shared with the benchmark suite (bench/), which has the same view flags.
add_library(voxel_view_flags STATIC camera_flags.cpp)
target_include_directories(voxel_view_flags PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxel_view_flags PUBLIC voxel_renderer voxel_ingest CLI11::CLI11)
# The options of `voxel ingest`, shared with the Python module (python/).
add_library(voxel_ingest_flags STATIC ingest_flags.cpp)
target_include_directories(voxel_ingest_flags PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(voxel_ingest_flags PUBLIC voxel_ingest CLI11::CLI11)

add_executable(voxel
  main.cpp
  cli_render.cpp
  overlay_flags.cpp
  cli_info.cpp
  cli_bench_adapter.cpp
  cli_ingest.cpp
  cli_flyover.cpp
  progress.cpp
  error_names.cpp
  suggest.cpp
  cli_serve.cpp
  version.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
)
target_link_libraries(voxel PRIVATE voxel_view_flags voxel_ingest_flags voxel_overlay voxel_renderer voxel_ingest voxel_flyover voxel_server
                      voxel_config voxel_codec voxel_geographiclib CLI11::CLI11 Threads::Threads)
target_link_libraries(voxel PRIVATE PNG::PNG GDAL::GDAL)
target_compile_definitions(voxel PRIVATE VOXEL_HTTPLIB_VERSION="${HTTPLIB_VERSION}")

# The git revision for --version, regenerated on every build (rewritten only when it changed).
add_custom_target(voxel_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp
  COMMENT "git revision for voxel --version")
add_dependencies(voxel voxel_git_revision)

# The man page, made from `voxel --help` by help2man (Debian package help2man) when it is there.
find_program(VOXEL_HELP2MAN help2man)
if(VOXEL_HELP2MAN)
  add_custom_command(TARGET voxel POST_BUILD
    COMMAND ${VOXEL_HELP2MAN} --no-info --no-discard-stderr --name "Voxel Space terrain rendering"
            --section 1 --output ${CMAKE_CURRENT_BINARY_DIR}/voxel.1 $<TARGET_FILE:voxel>
    COMMENT "man page voxel.1 (help2man)")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/voxel.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  # One page per subcommand, voxel-render(1) ..., from `voxel SUB --help` (bench runs voxel-bench:
  # its page is voxel.1's bench line).
  foreach(sub render info ingest flyover serve)
    add_custom_command(TARGET voxel POST_BUILD
      COMMAND ${VOXEL_HELP2MAN} --no-info --no-discard-stderr --name "voxel ${sub}" --section 1
              "--help-option=${sub} --help" --output ${CMAKE_CURRENT_BINARY_DIR}/voxel-${sub}.1 $<TARGET_FILE:voxel>
      COMMENT "man page voxel-${sub}.1 (help2man)")
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/voxel-${sub}.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endforeach()
endif()

install(TARGETS voxel RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
