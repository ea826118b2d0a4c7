# libFuzzer targets (issue 11), built with clang when -DVOXEL_FUZZ=ON (scripts/fuzz.sh does it):
# each target reads one input and must neither crash nor trip ASan/UBSan; any voxel::Error,
# HttpError or JSON error is an expected refusal. Seed corpora: tests/fuzz/corpus/<target>/.
set(VOXEL_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all)
function(voxel_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${VOXEL_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${VOXEL_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

voxel_fuzz_target(fuzz_render_query voxel_server voxel_ingest PkgConfig::HTTPLIB)  # server/src headers include ingest's
target_include_directories(fuzz_render_query PRIVATE ${CMAKE_SOURCE_DIR}/server/src)
voxel_fuzz_target(fuzz_manifest voxel_renderer)
voxel_fuzz_target(fuzz_tile_png voxel_renderer)
voxel_fuzz_target(fuzz_flyover_spec voxel_flyover voxel_renderer)
voxel_fuzz_target(fuzz_config voxel_config)
voxel_fuzz_target(fuzz_geotiff_ingest voxel_ingest GDAL::GDAL)
