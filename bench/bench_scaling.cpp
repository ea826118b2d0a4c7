#include "bench_scaling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "bench_synthetic.hpp"
#include "voxel/render/dataset.hpp"

namespace voxel::bench {

namespace {

constexpr std::uint64_t kCacheBudget = std::uint64_t(64) << 20;

// Inside the small map, so both datasets show the same ground: looking north from near the
// bottom edge, 1000 cells far, 90 degree fov (the frustum stays within x in [24, 2024]).
Camera work_camera(int w, int h, double distance) {
  return Camera{.x = 1024.3,
                .y = 2000.6,
                .z = 380,
                .heading_deg = 0,
                .pitch_deg = -12,
                .width = w,
                .height = h,
                .distance = distance};
}

// Columns x depth steps: RenderStats.depth_steps sums the steps of each strip of columns; the
// renderer splits the image into strips of max(8, width / 32) columns (renderer/src/render.cpp),
// so a strip's steps times its columns is the work. Recomputed here, since stats do not say it.
double column_steps(const Camera& c, std::uint64_t depth_steps) {
  const int strip = std::max(8, c.width / 32), strips = (c.width + strip - 1) / strip;
  return double(depth_steps) / strips * c.width;
}

// Min and median of 7: on a shared machine the minimum is the least disturbed figure.
nlohmann::json timed(const Terrain& t, const Camera& c, const Quality& q) {
  const Timing tm = time_render(t, c, {}, q, 7);
  const double work = column_steps(c, tm.depth_steps);
  return {{"width", c.width},
          {"height", c.height},
          {"pixels", std::int64_t(c.width) * c.height},
          {"distance", c.distance},
          {"ms", tm.min_ms},
          {"ms_median", tm.median_ms},
          {"depth_steps", tm.depth_steps},
          {"column_steps", work},
          {"ns_per_column_step", work > 0 ? tm.min_ms * 1e6 / work : 0.0},
          {"ns_per_pixel", tm.min_ms * 1e6 / double(std::int64_t(c.width) * c.height)}};
}

nlohmann::json dataset_view(const SyntheticInfo& ds, const Camera& camera, const Quality& q, const std::string& what) {
  const std::uint64_t rss_before = vm_rss_kib();
  auto cache = std::make_shared<TileCache>(kCacheBudget);
  auto terrain = open_dataset(ds.dir, cache);
  RenderOutput first = render(*terrain, camera, {}, q);
  const std::uint64_t loaded = terrain->tiles_loaded();
  const Timing tm = time_render(*terrain, camera, {}, q, 3, false);
  const TileCacheStats st = cache->stats();
  nlohmann::json j = {{"view", what},
                      {"dataset", ds.dir},
                      {"side", ds.side},
                      {"tiles_in_dataset", ds.tiles},
                      {"tiles_loaded_first_frame", loaded},
                      {"tiles_loaded_after_timing", terrain->tiles_loaded()},
                      {"tiles_pinned", first.stats.tiles_used},
                      {"cache_bytes", st.bytes},
                      {"cache_budget", st.budget},
                      {"cache_entries", st.entries},
                      {"cache_evictions", st.evictions},
                      {"rss_before_kib", rss_before},
                      {"rss_after_kib", vm_rss_kib()},
                      {"ms_first_frame", first.stats.ms},
                      {"ms", tm.median_ms},
                      {"camera", camera_json(camera)}};
  progress("scaling: " + what + " over " + std::to_string(ds.side) + "^2: " + std::to_string(loaded) + " of " +
           std::to_string(ds.tiles) + " tiles read, cache " + std::to_string(st.bytes >> 20) + " MiB of " +
           std::to_string(st.budget >> 20) + " MiB, VmRSS " + std::to_string(vm_rss_kib() / 1024) + " MiB");
  return j;
}

// Wide views marching across the large map through a small cache: tiles read grow with the
// ground covered, the cache's bytes stay within its budget (tiles one render pins may exceed it
// while that render runs), and resident memory stays flat.
nlohmann::json moving_views(const SyntheticInfo& ds, const Quality& q) {
  constexpr std::uint64_t kSmallBudget = std::uint64_t(16) << 20;
  auto cache = std::make_shared<TileCache>(kSmallBudget);
  auto terrain = open_dataset(ds.dir, cache);
  nlohmann::json rows = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) {
    Camera c = work_camera(640, 360, 3000);
    c.x = 2000 + 2400.0 * k;
    c.y = 14000 - 1500.0 * k;
    c.z = 800;
    c.heading_deg = 30;
    c.pitch_deg = -15;
    RenderOutput out = render(*terrain, c, {}, q);
    const TileCacheStats st = cache->stats();
    rows.push_back({{"view", k},
                    {"tiles_loaded", terrain->tiles_loaded()},
                    {"tiles_pinned", out.stats.tiles_used},
                    {"cache_bytes", st.bytes},
                    {"cache_budget", st.budget},
                    {"evictions", st.evictions},
                    {"rss_kib", vm_rss_kib()},
                    {"ms", out.stats.ms}});
  }
  progress("scaling: 6 moving views over 16384^2: " + std::to_string(terrain->tiles_loaded()) + " tiles read, cache " +
           std::to_string(cache->stats().bytes >> 20) + " MiB of 16 MiB, VmRSS " + std::to_string(vm_rss_kib() / 1024) +
           " MiB");
  return rows;
}

// Least squares ms = c + a * column_steps over every pixels/distance row: a fixed cost per frame
// (threads, pinning tiles) plus a cost per unit of work. The worst row's distance from the line
// says how near linear the cost is.
nlohmann::json fit_cost_model(const nlohmann::json& out) {
  std::vector<std::array<double, 2>> rows;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const char* part : {"pixels", "distance"})
    for (const auto& r : out[part]) {
      const double x = r["column_steps"], y = r["ms"];
      rows.push_back({x, y});
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
  const double n = double(rows.size()), det = n * sxx - sx * sx;
  if (rows.size() < 2 || det == 0) return nullptr;
  const double a = (n * sxy - sx * sy) / det, c = (sy - a * sx) / n;
  double worst = 0;
  for (auto [x, y] : rows) worst = std::max(worst, std::abs(c + a * x - y) / y);
  return {{"ms_per_frame", c}, {"ns_per_column_step", a * 1e6}, {"max_relative_residual", worst}};
}

}  // namespace

nlohmann::json run_scaling(const Paths& paths) {
  nlohmann::json out;
  const fs::path datasets = paths.out / "datasets";
  fs::create_directories(datasets);
  progress("scaling: writing (or reusing) the synthetic 2048^2 and 16384^2 datasets");
  const SyntheticInfo small = make_synthetic_dataset((datasets / "synthetic_2048").string(), 2048);
  const SyntheticInfo large = make_synthetic_dataset((datasets / "synthetic_16384").string(), 16384);
  out["datasets"] = nlohmann::json::array();
  for (const auto* d : {&small, &large})
    out["datasets"].push_back({{"dir", d->dir},
                               {"side", d->side},
                               {"levels", d->levels},
                               {"tiles", d->tiles},
                               {"write_seconds", d->seconds},
                               {"reused", d->reused}});

  const Quality q = quality_preset("balanced");
  // Same view, small and large dataset: the large one must read only what the view touches.
  out["dataset_size"] = nlohmann::json::array();
  out["dataset_size"].push_back(dataset_view(small, work_camera(640, 360, 1000), q, "same view"));
  out["dataset_size"].push_back(dataset_view(large, work_camera(640, 360, 1000), q, "same view"));
  // A wide high view over the large map: many tiles over all levels pass through a 64 MiB cache.
  Camera wide = work_camera(640, 360, 12000);
  wide.x = 8192;
  wide.y = 15000;
  wide.z = 2500;
  wide.pitch_deg = -20;
  out["dataset_size"].push_back(dataset_view(large, wide, q, "wide view"));
  out["moving"] = moving_views(large, q);

  // Pixels and distance over the large map, well inside it, so every distance sees ground.
  auto cache = std::make_shared<TileCache>(std::uint64_t(256) << 20);
  auto terrain = open_dataset(large.dir, cache);
  auto inner = [](int w, int h, double d) {
    Camera c = work_camera(w, h, d);
    c.x += 7168;
    c.y += 10000;
    return c;
  };
  out["pixels"] = nlohmann::json::array();
  for (auto [w, h] : {std::pair{320, 180}, {640, 360}, {960, 540}, {1280, 720}, {1920, 1080}}) {
    progress("scaling: " + std::to_string(w) + "x" + std::to_string(h));
    out["pixels"].push_back(timed(*terrain, inner(w, h, 1000), q));
  }
  out["distance"] = nlohmann::json::array();
  for (double d : {125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0}) {
    progress("scaling: distance " + std::to_string(int(d)));
    out["distance"].push_back(timed(*terrain, inner(640, 360, d), q));
  }
  out["model"] = fit_cost_model(out);
  out["quality"] = "balanced";
  out["cache_budget_bytes"] = kCacheBudget;
  return out;
}

}  // namespace voxel::bench
