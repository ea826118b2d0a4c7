// The README's "C++ library" example, as written there (check_package.sh runs it).
#include <memory>

#include "voxel/codec/png.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

int main() {
  auto terrain = voxel::open_dataset("rmnp", std::make_shared<voxel::TileCache>());
  voxel::Camera cam{.x = 75, .y = 200, .z = voxel::metres_to_cells(terrain->info(), 5000)};
  voxel::codec::write_png("view.png", voxel::render(*terrain, cam, {}, voxel::quality_preset("fast")).image);
}
