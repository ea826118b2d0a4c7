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
)
target_include_directories(voxel_flyover PUBLIC include PRIVATE src)
target_link_libraries(voxel_flyover
  PUBLIC voxel_renderer
  PRIVATE voxel_ingest voxel_geographiclib LibArchive::LibArchive)
