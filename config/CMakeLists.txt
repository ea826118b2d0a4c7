# Server configuration (JSON) loader and validator; voxel.json beside it is the documented default.
add_library(voxel_config src/config_json.cpp src/config_load.cpp)
target_include_directories(voxel_config PUBLIC include)
# Only the header-only voxel::Error is used from the renderer.
target_include_directories(voxel_config PUBLIC ${PROJECT_SOURCE_DIR}/renderer/include)
target_link_libraries(voxel_config PUBLIC nlohmann_json::nlohmann_json)
