#pragma once
// voxel.Image: a rendered (or read) RGB image, its depth when asked for, and the render's figures.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "voxel/core/image.hpp"

namespace voxel::python {

struct PyImage {
  Image image;
  std::optional<DepthImage> depth;                  // render(depth=True)
  nlohmann::json stats = nlohmann::json::object();  // render(): ms, tiles_used, warnings, ...
  std::string pose;  // render(): the still's pose JSON (voxel/render/pose.hpp), written into saved files
};

}  // namespace voxel::python
