#include "bench_synthetic.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <vector>

#include "voxel/core/error.hpp"
#include "voxel/core/thread_pool.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/render/dataset.hpp"

namespace voxel::bench {

namespace {

constexpr int kTile = 256;
constexpr double kScale = 0.01;  // metres per code

// h(x, y) = 180 + sum_k a_k * X_k(x) * Y_k(y), metres, x and y in level-0 cells; incommensurate
// wavelengths so a 16384^2 map does not repeat.
struct Term {
  double a, kx, px, ky, py;
};
constexpr Term kTerms[] = {{70, 2 * M_PI / 1289, 0.3, 2 * M_PI / 1733, 1.1},
                           {35, 2 * M_PI / 389, 1.7, 2 * M_PI / 431, 0.2},
                           {12, 2 * M_PI / 97, 0.9, 2 * M_PI / 113, 2.4}};
constexpr double kBase = 180, kMax = kBase + 70 + 35 + 12;

std::array<std::uint8_t, 3> color_of(double h, double slope_x, double slope_y) {
  const double t = std::clamp((h - (kBase - 117)) / 234.0, 0.0, 1.0);
  // Light from the north-west, as the ingest's default hillshade.
  const double shade = std::clamp(0.75 + 0.9 * (slope_x * -0.7 + slope_y * -0.7), 0.3, 1.2);
  const double r = 60 + 150 * t, g = 120 + 80 * t - 40 * t * t, b = 50 + 120 * t * t;
  return {std::uint8_t(std::clamp(r * shade, 0.0, 255.0)), std::uint8_t(std::clamp(g * shade, 0.0, 255.0)),
          std::uint8_t(std::clamp(b * shade, 0.0, 255.0))};
}

// Tile (tx, ty) of level k: samples at level-0 positions ((i + 0.5) 2^k, (j + 0.5) 2^k).
void write_tile(DatasetWriter& writer, const TerrainInfo& info, int level, int tx, int ty) {
  const int w = std::min(kTile, info.level_width(level) - tx * kTile);
  const int h = std::min(kTile, info.level_height(level) - ty * kTile);
  const double cell = double(1 << level);
  std::vector<double> X[3], dX[3], Y[3], dY[3];
  for (int k = 0; k < 3; ++k) {
    const Term& t = kTerms[k];
    for (int i = 0; i < w; ++i) {
      const double x = (tx * kTile + i + 0.5) * cell;
      X[k].push_back(std::sin(t.kx * x + t.px));
      dX[k].push_back(t.kx * std::cos(t.kx * x + t.px));
    }
    for (int j = 0; j < h; ++j) {
      const double y = (ty * kTile + j + 0.5) * cell;
      Y[k].push_back(std::cos(t.ky * y + t.py));
      dY[k].push_back(-t.ky * std::sin(t.ky * y + t.py));
    }
  }
  GreyImage heights;
  heights.width = w;
  heights.height = h;
  heights.bits = 16;
  heights.value.resize(std::size_t(w) * h);
  Image colors(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double z = kBase, sx = 0, sy = 0;
      for (int k = 0; k < 3; ++k) {
        z += kTerms[k].a * X[k][i] * Y[k][j];
        sx += kTerms[k].a * dX[k][i] * Y[k][j];
        sy += kTerms[k].a * X[k][i] * dY[k][j];
      }
      heights.value[std::size_t(j) * w + i] = std::uint16_t(std::lround(z / kScale));
      auto c = color_of(z, sx, sy);
      std::copy(c.begin(), c.end(), colors.pixel(i, j));
    }
  writer.write_tile(level, tx, ty, heights, colors);  // PNG zlib level 1: DatasetWriter's default
}

}  // namespace

SyntheticInfo make_synthetic_dataset(const std::string& dir, int side, bool texel_store) {
  SyntheticInfo s;
  s.dir = dir;
  s.side = side;
  Manifest m;
  m.width = m.height = side;
  m.tile_size = kTile;
  m.levels = 1;
  while (((side + (1 << (m.levels - 1)) - 1) >> (m.levels - 1)) > kTile && m.levels < 12) ++m.levels;
  m.bits = 16;
  m.scale = kScale;
  m.offset = 0;
  m.min_m = kBase - 117;
  m.max_m = kMax;
  m.cell_size_m = {1, 1};
  m.periodic = false;
  m.extra = {{"generator", "voxel bench --suite (synthetic sine hills)"}};
  const TerrainInfo info = m.info("synthetic");
  s.levels = m.levels;
  for (int k = 0; k < m.levels; ++k) s.tiles += info.tiles_x(k) * info.tiles_y(k);
  if (std::filesystem::exists(dir + "/manifest.json")) {
    const Manifest old = read_manifest(dir);
    if (old.width == side && old.height == side && old.levels == m.levels) {
      s.reused = true;
      return s;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  DatasetWriter writer(dir, m, true);
  if (texel_store) writer.write_texel_store(m);
  struct Job {
    int level, tx, ty;
  };
  std::vector<Job> jobs;
  for (int k = 0; k < m.levels; ++k)
    for (int ty = 0; ty < info.tiles_y(k); ++ty)
      for (int tx = 0; tx < info.tiles_x(k); ++tx) jobs.push_back({k, tx, ty});
  // Each level's folders exist before the threads race to create them.
  for (int k = 0; k < m.levels; ++k)
    for (const char* kind : {"height", "color"})
      std::filesystem::create_directories(std::filesystem::path(writer.temp_dir()) /
                                          std::string("L").append(std::to_string(k)) / kind);
  // On core's shared pool: the CPUs the process may use (affinity, cgroup quota), not the host's.
  try {
    parallel_for(int(jobs.size()), 0, [&](int n) {
      const Job& j = jobs[std::size_t(n)];
      write_tile(writer, info, j.level, j.tx, j.ty);
    });
  } catch (const std::exception& e) {
    throw Error(dir, std::string("writing the synthetic dataset failed: ") + e.what());
  }
  writer.commit(m);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace voxel::bench
