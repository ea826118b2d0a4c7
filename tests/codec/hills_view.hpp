#pragma once
// The codec suites' test image: a `balanced` view of the rolling hills, whose colours vary every
// sample (a worst case for 4:2:0 chroma and for the PNG filters).
#include "test_terrain.hpp"
#include "voxel/render/render.hpp"

namespace voxel::test {

inline Image hills_view(int w, int h) {
  auto terrain = hills_terrain(256);
  Camera c{.x = 100, .y = 40, .z = 90, .heading_deg = 30, .pitch_deg = -15, .width = w, .height = h, .distance = 400};
  return render(*terrain, c, Scene{}, quality_preset("balanced")).image;
}

}  // namespace voxel::test
