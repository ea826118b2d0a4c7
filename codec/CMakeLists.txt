# Image encoders for serving and writing views, tiles and frames: PNG (the one PNG path: ISA-L at
# level 1, else libdeflate and zlib; or libpng), JPEG (TurboJPEG), WebP (libwebp), and their
# decoders for the tests. The renderer keeps libpng for reading tiles and maps.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(LIBISAL REQUIRED IMPORTED_TARGET libisal)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
pkg_check_modules(LIBWEBP REQUIRED IMPORTED_TARGET libwebp)
pkg_check_modules(ZLIB_PC REQUIRED IMPORTED_TARGET zlib)
add_library(voxel_codec
  src/format.cpp
  src/metadata.cpp
  src/png.cpp
  src/png_fast.cpp
  src/png_filter.cpp
  src/png_libpng.cpp
  src/jpeg.cpp
  src/webp.cpp
)
target_include_directories(voxel_codec PUBLIC include PRIVATE src)
target_link_libraries(voxel_codec PUBLIC voxel_core PRIVATE PNG::PNG PkgConfig::LIBDEFLATE PkgConfig::LIBISAL PkgConfig::TURBOJPEG PkgConfig::LIBWEBP PkgConfig::ZLIB_PC)
voxel_package_library(voxel_codec codec)  # static + shared, exported as voxel::codec (cmake/VoxelPackage.cmake)
