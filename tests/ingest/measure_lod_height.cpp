// Measures which pyramid height downsampling (mean or max) makes the renderer's level-of-detail
// images closer to the `reference` image (which reads level 0 only). Not a ctest test: run
//   measure_lod_height DEM SCRATCH_DIR
// It ingests DEM twice (--lod-height mean / max), renders the same views with each preset and
// prints the mean absolute RGB error against reference and the share of pixels whose
// sky/terrain classification differs (silhouette error).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "voxel/ingest/ingest.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/tile_cache.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s DEM SCRATCH_DIR\n", argv[0]);
    return 2;
  }
  const std::string dem = argv[1], scratch = argv[2];
  std::filesystem::create_directories(scratch);
  std::shared_ptr<voxel::Terrain> terrains[2];
  const char* names[2] = {"mean", "max"};
  auto cache = std::make_shared<voxel::TileCache>(std::size_t(512) << 20);
  for (int k = 0; k < 2; ++k) {
    voxel::IngestOptions o{.dem = dem,
                           .out = scratch + "/lod_" + names[k],
                           .lod_height = k == 0 ? voxel::LodHeight::mean : voxel::LodHeight::max,
                           .force = true};
    voxel::ingest(o);
    terrains[k] = voxel::open_dataset(o.out, cache);
  }
  const auto& info = terrains[0]->info();
  voxel::Scene scene{.sky_flat = voxel::Rgb{0, 0, 255}};
  struct View {
    double x, y, z_agl_m, heading, pitch;
  };
  const View views[] = {
      {0.5, 0.5, 150, 135, -5}, {0.2, 0.8, 300, 60, -10}, {0.9, 0.5, 80, 270, 0}, {0.5, 0.95, 200, 0, -3}};
  for (const char* preset : {"fast", "balanced", "high"}) {
    double err[2] = {0, 0}, sil[2] = {0, 0};
    for (const auto& v : views) {
      voxel::Camera cam{.x = v.x * info.width, .y = v.y * info.height};
      const double ground = voxel::terrain_height_cells(*terrains[0], cam.x, cam.y);
      cam.z = ground + voxel::metres_to_cells(info, v.z_agl_m);
      cam.heading_deg = v.heading;
      cam.pitch_deg = v.pitch;
      cam.width = 320;
      cam.height = 200;
      cam.distance = 2000;
      auto ref = voxel::render(*terrains[0], cam, scene, voxel::quality_preset("reference")).image;
      for (int k = 0; k < 2; ++k) {
        auto img = voxel::render(*terrains[k], cam, scene, voxel::quality_preset(preset)).image;
        double e = 0, s = 0;
        for (int p = 0; p < img.width * img.height; ++p) {
          const auto* a = img.rgb.data() + 3 * p;
          const auto* b = ref.rgb.data() + 3 * p;
          e += (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2])) / 3.0;
          const bool sky_a = a[0] == 0 && a[1] == 0 && a[2] == 255, sky_b = b[0] == 0 && b[1] == 0 && b[2] == 255;
          s += sky_a != sky_b;
        }
        err[k] += e / (img.width * img.height) / std::size(views);
        sil[k] += 100.0 * s / (img.width * img.height) / std::size(views);
      }
    }
    std::printf("%-9s mean pyramid: %.2f grey levels, %.3f %% silhouette | max pyramid: %.2f, %.3f %%\n", preset,
                err[0], sil[0], err[1], sil[1]);
  }
}
