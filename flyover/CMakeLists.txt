# Flyover: camera paths (keyframes, interpolation, clearance) rendered as numbered frames.
add_library(voxel_flyover src/cli_flyover.cpp)
target_include_directories(voxel_flyover PUBLIC include)
target_link_libraries(voxel_flyover PUBLIC voxel_renderer CLI11::CLI11)
