#include "bench_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "voxel/core/error.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"

namespace voxel::bench {

namespace {

// A camera `agl_cells` above the exact ground at (x, y), or at absolute altitude when agl is false.
Camera camera_at(const Terrain& t, double x, double y, double z_cells, bool agl, double heading, double pitch,
                 double distance) {
  Camera c{.x = x, .y = y};
  const double ground = terrain_height_cells(t, x, y);
  c.z = agl ? (std::isfinite(ground) ? ground : 0) + z_cells : z_cells;
  c.heading_deg = heading;
  c.pitch_deg = pitch;
  c.fov_deg = 90;
  c.distance = distance;
  return c;
}

void add_comanche(SceneSet& set, const Paths& paths, const std::string& color, const std::string& height, double x,
                  double y, double heading) {
  const fs::path dir = paths.shared_data / "comanche";
  const std::string name = color.substr(0, color.find('.'));
  if (!fs::exists(dir / color) || !fs::exists(dir / height)) {
    set.skipped.push_back(name + ": " + (dir / color).string() + " is absent (set VOXEL_SHARED_DATA)");
    return;
  }
  auto terrain = open_map_pair((dir / color).string(), (dir / height).string());
  // Low: 30 cells (m) above the ground, looking slightly down; high: 300 cells, looking down 30 deg.
  set.views.push_back(
      {name + "-low", name + " low", terrain, camera_at(*terrain, x, y, 30, true, heading, -8, 1000), {}});
  set.views.push_back(
      {name + "-high", name + " high", terrain, camera_at(*terrain, x, y, 300, false, heading, -30, 1000), {}});
}

// 20 m cells; the suite's Longyearbyen cameras stand 35 % / 55 % across the map.
Camera longyearbyen_camera(const Terrain& terrain, double metres, bool agl, double heading, double pitch) {
  const TerrainInfo& info = terrain.info();
  return camera_at(terrain, 0.35 * info.width, 0.55 * info.height, metres_to_cells(info, metres), agl, heading, pitch,
                   800);
}

}  // namespace

std::vector<SceneView> longyearbyen_views(const std::shared_ptr<Terrain>& terrain) {
  // Low flight 150 m above the valley floor looking up Adventdalen-ward (east-north-east), high
  // flight at 2500 m looking down over the whole map.
  return {{"longyearbyen-low", "Longyearbyen low", terrain, longyearbyen_camera(*terrain, 150, true, 60, -4), {}},
          {"longyearbyen-high", "Longyearbyen high", terrain, longyearbyen_camera(*terrain, 2500, false, 60, -30), {}}};
}

std::vector<SceneView> random_views(const std::vector<SceneView>& fixed, std::uint32_t seed, int n) {
  std::vector<const SceneView*> firsts;  // each terrain's first view, in the order of `fixed`
  for (const SceneView& v : fixed)
    if (std::none_of(firsts.begin(), firsts.end(), [&](const SceneView* f) { return f->terrain == v.terrain; }))
      firsts.push_back(&v);
  std::vector<SceneView> out;
  if (firsts.empty()) return out;
  std::mt19937 rng(seed);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  for (int k = 0; k < n; ++k) {
    const SceneView& base = *firsts[std::size_t(k) % firsts.size()];
    const TerrainInfo& info = base.terrain->info();
    const double x = uniform(0.1, 0.9) * info.width, y = uniform(0.1, 0.9) * info.height;
    const double heading = uniform(0, 360), pitch = uniform(-40, 0);
    const double agl_m = std::exp(uniform(std::log(15.0), std::log(600.0)));
    char id[32];
    std::snprintf(id, sizeof id, "random-%02d", k);
    const std::string name = info.name.empty() ? base.id : info.name;
    out.push_back(
        {id, std::string(id) + " " + name, base.terrain,
         camera_at(*base.terrain, x, y, metres_to_cells(info, agl_m), true, heading, pitch, base.camera.distance),
         base.scene});
  }
  return out;
}

SceneSet load_scenes(const Paths& paths) {
  SceneSet set;
  add_comanche(set, paths, "C1W.png", "D1.png", 512, 800, 0);
  add_comanche(set, paths, "C7W.png", "D7.png", 300, 300, 135);
  const fs::path dem = paths.source_root / "data" / "longyearbyen_DEM_1995.tif";
  if (!fs::exists(dem)) {
    set.skipped.push_back("Longyearbyen: " + dem.string() + " is absent");
    return set;
  }
  set.longyearbyen_dem = dem.string();
  set.longyearbyen_dataset = (paths.out / "datasets" / "longyearbyen_16").string();
  if (!fs::exists(fs::path(set.longyearbyen_dataset) / "manifest.json")) {
    fs::create_directories(paths.out / "datasets");
    IngestOptions o{.dem = set.longyearbyen_dem, .out = set.longyearbyen_dataset, .bits = 16, .force = true};
    progress("ingesting " + o.dem);
    ingest(o);
  }
  auto terrain = open_dataset(set.longyearbyen_dataset, std::make_shared<TileCache>());
  for (auto& v : longyearbyen_views(terrain)) set.views.push_back(std::move(v));
  // Water (issue 10): the low flight turned west-north-west, to Adventfjorden and its shore, with
  // the sea raised to 40 m, so that the water surface and its shoreline are measured like terrain.
  SceneView water{
      "longyearbyen-water", "Longyearbyen water", terrain, longyearbyen_camera(*terrain, 150, true, 300, -4), {}};
  water.scene.sea_level = 40.0;
  set.views.push_back(std::move(water));
  return set;
}

}  // namespace voxel::bench
