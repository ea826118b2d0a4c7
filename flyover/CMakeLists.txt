# FFmpeg's libraries encode flyover videos (Debian: libavcodec-dev libavformat-dev libavutil-dev libswscale-dev).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
# Flyover: camera paths (keyframes, interpolation, clearance) rendered as numbered frames.
add_library(voxel_flyover
  src/spec.cpp
  src/path.cpp
  src/ground_envelope.cpp
  src/camera_path.cpp
  src/hash.cpp
  src/plan.cpp
  src/frame_range.cpp
  src/frames_json.cpp
  src/contact_sheet.cpp
  src/zip.cpp
  src/run_dir.cpp
  src/video.cpp
  src/video_stream.cpp
  src/gif_palette.cpp
)
target_include_directories(voxel_flyover PUBLIC include PRIVATE src)
target_link_libraries(voxel_flyover
  PUBLIC voxel_renderer voxel_overlay voxel_codec
  PRIVATE voxel_ingest voxel_geographiclib LibArchive::LibArchive PkgConfig::FFMPEG)
voxel_package_library(voxel_flyover flyover)  # static + shared, exported as voxel::flyover (cmake/VoxelPackage.cmake)
