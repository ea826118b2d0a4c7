# Server configuration (JSON) loader and validator.
add_library(voxel_config INTERFACE)
target_include_directories(voxel_config INTERFACE include)
