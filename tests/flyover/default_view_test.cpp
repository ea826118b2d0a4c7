// Issue 29: the one default camera (voxel/render/suggested_camera.hpp) frames the terrain: on
// every shipped dataset (data/, ingested as scripts/demo.sh does), the default view at the
// default size shows terrain in at least 60 % of its pixels, counted from the depth buffer (sky:
// no finite depth), and in at least the fraction the camera's own lower bound promises.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "dataset_cache.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/suggested_camera.hpp"

namespace fs = std::filesystem;

namespace {
std::string source(const std::string& path) { return std::string(VOXEL_SOURCE_DIR) + "/" + path; }
}  // namespace

TEST(DefaultView, TerrainFillsMostOfTheFirstViewOfEveryShippedDataset) {
  if (!fs::exists(source("data/rmnp_dem.tif"))) GTEST_SKIP() << "shipped data/ not found";
  const std::vector<std::pair<std::string, std::string>> shipped = {
      {"rmnp", flyover_test::cached_ingest(
                   "rmnp_demo", {.dem = source("data/rmnp_dem.tif"), .imagery = {source("data/rmnp_rgb.tif")}})},
      {"longyearbyen",
       flyover_test::cached_ingest("longyearbyen_demo", {.dem = source("data/longyearbyen_DEM_1995.tif")})}};
  for (const auto& [name, dir] : shipped) {
    auto terrain = voxel::open_dataset(dir, std::make_shared<voxel::TileCache>(std::uint64_t(256) << 20));
    const voxel::TerrainInfo& info = terrain->info();
    const voxel::SuggestedCamera s = voxel::suggested_camera(info);
    voxel::Camera c;  // the default size and field of view
    c.x = s.x;
    c.y = s.y;
    c.z = voxel::metres_to_cells(info, s.alt_m);
    c.heading_deg = s.heading_deg;
    c.pitch_deg = s.pitch_deg;
    c.distance = s.distance;
    voxel::RenderOptions options;
    options.want_depth = true;
    const auto out = voxel::render(*terrain, c, voxel::Scene{}, voxel::quality_preset("balanced"), options);
    std::size_t ground = 0;
    for (float d : out.depth.depth) ground += std::isfinite(d);
    const double fill = double(ground) / double(out.depth.depth.size());
    EXPECT_GE(fill, 0.6) << name;
    EXPECT_GE(fill, voxel::suggested_fill_bound(info, c) - 0.01) << name << ": below the camera's own bound";
    EXPECT_LT(fill, 1.0) << name << ": some sky, as a person frames a landscape";
    std::cout << name << ": terrain in " << fill * 100 << " % of the default view (bound "
              << voxel::suggested_fill_bound(info, c) * 100 << " %), pitch " << s.pitch_deg << ", alt " << s.alt_m
              << " m\n";
  }
}
