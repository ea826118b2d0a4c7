# Header-only pieces every library shares: voxel::Error, FNV-1a hashing, image value types.
add_library(voxel_core INTERFACE)
target_include_directories(voxel_core INTERFACE include)
