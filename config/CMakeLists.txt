# Server configuration (JSON) loader and validator; voxel.json beside it is the documented default.
add_library(voxel_config src/config_json.cpp src/config_load.cpp)
target_include_directories(voxel_config PUBLIC include)
target_link_libraries(voxel_config PUBLIC voxel_core nlohmann_json::nlohmann_json)
voxel_package_library(voxel_config config)  # static + shared, exported as voxel::config (cmake/VoxelPackage.cmake)
