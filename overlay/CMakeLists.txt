# Overlays over a finished render (issue 29): labels, north arrow, scale bar, title. Below app/,
# server/ and flyover/; FreeType draws the text (Debian libfreetype-dev, fonts-dejavu-core).
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
add_library(voxel_overlay
  src/label_text.cpp
  src/layout.cpp
  src/draw.cpp
  src/font.cpp
)
target_include_directories(voxel_overlay PUBLIC include PRIVATE src)
target_link_libraries(voxel_overlay PUBLIC voxel_renderer PRIVATE PkgConfig::FREETYPE)
voxel_package_library(voxel_overlay overlay)  # static + shared, exported as voxel::overlay (cmake/VoxelPackage.cmake)
