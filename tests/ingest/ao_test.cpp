// Ambient occlusion (--ao, issue 10): the baked sky-view factor against a brute-force horizon
// scan of the DEM's bilinear surface (rays marched in steps of 1/10 sample) on a synthetic crater and a
// V valley; 1 on flat ground; nodata never occludes.
#include <cmath>
#include <functional>
#include <numbers>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

class Ao : public Scratch {};

constexpr double kCell = 10;  // metres
constexpr int kDirections = 16, kRadius = 24;

// SVF = 1 - mean over the directions of sin(max(0, horizon angle)), the horizon found by marching
// the DEM's bilinear surface (the samples f(i, j), metres; sample centres at integers) from the
// sample centre up to the radius or the outermost sample centres.
double brute_svf(const std::vector<double>& grid, int i, int j, int w, int h) {
  auto g = [&](int x, int y) { return grid[std::size_t(y) * w + x]; };
  auto f = [&](double x, double y) {
    const int x0 = std::min(int(x), w - 2), y0 = std::min(int(y), h - 2);
    const double tx = x - x0, ty = y - y0;
    return (g(x0, y0) * (1 - tx) + g(x0 + 1, y0) * tx) * (1 - ty) +
           (g(x0, y0 + 1) * (1 - tx) + g(x0 + 1, y0 + 1) * tx) * ty;
  };
  double sum = 0;
  for (int k = 0; k < kDirections; ++k) {
    const double a = 2 * std::numbers::pi * k / kDirections, ux = std::sin(a), uy = -std::cos(a);
    double best = 0;
    for (double t = 0.1; t <= kRadius; t += 0.1) {
      const double x = i + t * ux, y = j + t * uy;
      if (x < 0 || x > w - 1 || y < 0 || y > h - 1) break;  // the last sample centres
      best = std::max(best, (f(x, y) - f(i, j)) / (t * kCell));
    }
    sum += best / std::sqrt(1 + best * best);
  }
  return 1 - sum / kDirections;
}

struct Result {
  double worst = 0, mean = 0, min_svf = 1;
};

// Ingests f with --ao and the shade off (grey = 255 x SVF) and compares every sample.
Result run(Ao& test, const std::string& name, int w, int h, const std::function<double(double, double)>& f,
           const std::string& dir) {
  const std::string dem = dir + "/" + name + ".tif";
  write_dem(dem, w, h, {500000, kCell, 0, 7000000, 0, -kCell}, "EPSG:32633", [&](int i, int j) { return f(i, j); });
  voxel::IngestOptions o{.dem = dem,
                         .out = dir + "/" + name,
                         .hillshade = voxel::HillshadeAlgorithm::none,
                         .color = voxel::ColorMode::shade,
                         .ao = true,
                         .ao_directions = kDirections,
                         .ao_radius = kRadius};
  o.tile = 32;  // several strips: the halo must carry the rays across strip borders
  voxel::ingest(o);
  const auto grey = DatasetReader(o.out).color0(0);
  std::vector<double> grid(std::size_t(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) grid[std::size_t(j) * w + i] = f(i, j);
  Result r;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double ref = brute_svf(grid, i, j, w, h);
      const double d = std::abs(grey.at(i, j) / 255.0 - ref);
      r.worst = std::max(r.worst, d);
      r.mean += d;
      r.min_svf = std::min(r.min_svf, ref);
    }
  r.mean /= double(w) * h;
  (void)test;
  return r;
}

TEST_F(Ao, CraterMatchesABruteForceHorizonScan) {
  // A bowl 300 m deep and 30 samples in radius with a rim, on a plain.
  auto crater = [](double x, double y) {
    const double r = std::hypot(x - 40, y - 40);
    return r < 30 ? 100 + 300 * (r / 30) * (r / 30)
                  : 400 * std::exp(-(r - 30) / 8) + 100 * (1 - std::exp(-(r - 30) / 8));
  };
  const Result r = run(*this, "crater", 81, 81, crater, dir_.string());
  std::printf("crater: worst %.4f mean %.4f\n", r.worst, r.mean);
  EXPECT_LT(r.min_svf, 0.75);  // the scene does occlude
  // Measured: worst 0.054 (nearest samples instead of the bilinear line on the steep rim), mean 0.014.
  EXPECT_LE(r.worst, 0.07);
  EXPECT_LE(r.mean, 0.02);
}

TEST_F(Ao, VValleyMatchesABruteForceHorizonScan) {
  // Slopes of 1 m per metre either side of a valley floor line at x = 30.
  auto valley = [](double x, double) { return 100 + std::abs(x - 30) * kCell; };
  const Result r = run(*this, "valley", 61, 40, valley, dir_.string());
  EXPECT_LT(r.min_svf, 0.75);
  // Measured: worst 0.033 (at the floor), mean 0.009.
  EXPECT_LE(r.worst, 0.05);
  EXPECT_LE(r.mean, 0.015);
  std::printf("valley: worst %.4f mean %.4f\n", r.worst, r.mean);
}

TEST_F(Ao, FlatGroundIsUnoccludedAndNodataNeverOccludes) {
  const std::string dem = path("flat.tif");
  write_dem(
      dem, 60, 60, {500000, kCell, 0, 7000000, 0, -kCell}, "EPSG:32633",
      [](int i, int j) { return (i >= 20 && i < 40 && j >= 20 && j < 40) ? -9999.0 : 50.0; }, -9999.0);
  voxel::IngestOptions o{.dem = dem,
                         .out = path("ds"),
                         .hillshade = voxel::HillshadeAlgorithm::none,
                         .color = voxel::ColorMode::shade,
                         .fill_distance = 0,
                         .ao = true};
  voxel::ingest(o);
  const auto grey = DatasetReader(o.out).color0(0);
  for (int j = 0; j < 60; ++j)
    for (int i = 0; i < 60; ++i)
      if (!(i >= 20 && i < 40 && j >= 20 && j < 40)) {
        EXPECT_EQ(grey.at(i, j), 255) << i << "," << j;
      }
  EXPECT_EQ(DatasetReader(o.out).m.extra["ambient_occlusion"]["radius_samples"], 32);
}

}  // namespace
