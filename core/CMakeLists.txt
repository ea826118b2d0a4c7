# What every library shares: voxel::Error, FNV-1a hashing, image value types, text of numbers and
# colours, and the one worker pool of the process (renders and encoders share it).
add_library(voxel_core STATIC src/thread_pool.cpp src/block_pool.cpp src/atomic_file.cpp)
target_include_directories(voxel_core PUBLIC include)
target_link_libraries(voxel_core PUBLIC Threads::Threads)
voxel_package_library(voxel_core core)  # static + shared, exported as voxel::core (cmake/VoxelPackage.cmake)
