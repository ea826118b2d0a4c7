#pragma once
// How `voxel` reports a voxel::Error: the renderer names its own fields ("camera.fov_deg"); the
// user gave a flag, so the parameter table (voxel/render/params.hpp) names that ("--fov").
#include <string>

#include "voxel/core/error.hpp"

namespace voxel::cli {

// "--fov: 0.05 is outside ..." for a renderer field, e.what() for any other subject.
std::string error_text(const Error& e);

}  // namespace voxel::cli
