#pragma once
// Whether the sweep may skip a depth step whose ground line cannot rise above what a strip has
// drawn (the tiles' block maxima, voxel/render/texel.hpp). On by default: the image is the same
// either way. Tests turn it off to check that, and `voxel bench --no-culling` to measure what it
// saves.
namespace voxel {

void set_sweep_culling(bool allowed);
bool sweep_culling();

}  // namespace voxel
