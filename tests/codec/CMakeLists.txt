# The encoders against real decoders: libpng and pngcheck for PNG, TurboJPEG and libwebp for the
# lossy formats, on rendered views.
add_executable(codec_test codec_test.cpp)
target_link_libraries(codec_test PRIVATE voxel_codec voxel_renderer voxel_test_support GTest::gtest_main)
target_include_directories(codec_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
gtest_discover_tests(codec_test PROPERTIES LABELS codec DISCOVERY_TIMEOUT 60)

# Stills that carry their pose: PNG iTXt/sRGB (pngcheck -v), JPEG XMP (GDAL), WebP XMP (libwebp's demuxer).
pkg_check_modules(LIBWEBPDEMUX REQUIRED IMPORTED_TARGET libwebpdemux)
add_executable(metadata_test metadata_test.cpp)
target_link_libraries(metadata_test PRIVATE voxel_codec voxel_renderer voxel_test_support GDAL::GDAL
  PkgConfig::LIBWEBPDEMUX GTest::gtest_main)
target_include_directories(metadata_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
gtest_discover_tests(metadata_test PROPERTIES LABELS codec DISCOVERY_TIMEOUT 60)
