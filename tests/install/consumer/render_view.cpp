// Renders the install check's view (check_package.sh passes the same camera to `voxel render`) of
// a dataset with the installed renderer and writes it as a PNG.
// Usage: render_view DATASET OUT.png
#include <cstdio>
#include <exception>
#include <memory>

#include "voxel/codec/png.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DATASET OUT.png\n", argv[0]);
    return 2;
  }
  try {
    auto terrain = voxel::open_dataset(argv[1], std::make_shared<voxel::TileCache>());
    voxel::Scene scene;
    scene.vertical_exaggeration = 1.5;
    scene.curvature = false;  // the CLI's --curvature off (its earth radius comes from ingest's GeoRef)
    voxel::Camera camera;
    camera.x = 75;
    camera.y = 200;
    camera.z = voxel::metres_to_cells(terrain->info(), 5000, scene.vertical_exaggeration);
    camera.heading_deg = 0;
    camera.pitch_deg = -10;
    camera.fov_deg = 75;
    camera.width = 320;
    camera.height = 180;
    camera.distance = 300;
    voxel::RenderOutput out = voxel::render(*terrain, camera, scene, voxel::quality_preset("fast"));
    voxel::codec::write_png(argv[2], out.image);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_view: %s\n", e.what());
    return 1;
  }
  return 0;
}
