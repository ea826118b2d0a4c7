#pragma once
// The generated "hills" dataset of the server and CLI tests: smooth hills of 0..~120 m whose colour
// encodes the height (red = 40 + metres, green = 90 + metres), written with DatasetWriter.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "voxel/core/image.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/render/dataset.hpp"

namespace voxel::test {

inline double hill_height_m(double x, double y) {
  return 60 + 35 * std::sin(x * 0.05) * std::cos(y * 0.07) + 25 * std::sin((x + 2 * y) * 0.013);
}

struct GeneratedDataset {
  int width = 300, height = 200, tile_size = 128, levels = 2;
  double cell_size_m = 1;
  nlohmann::json extra = nlohmann::json::object();  // crs, geotransform for a georeferenced one
  // Another terrain: metres at a level-0 point (unset: hill_height_m), within [0, max_m].
  std::function<double(double, double)> height_m;
  double max_m = 120;
};

// A georeferenced one on UTM 33N (EPSG:32633), `cell_m` metre cells, its north-west corner at
// (west, north) metres.
inline GeneratedDataset utm33_dataset(double cell_m, double west, double north) {
  GeneratedDataset spec;
  spec.cell_size_m = cell_m;
  spec.extra = {{"crs", {{"wkt", "EPSG:32633"}, {"epsg", 32633}}},
                {"geotransform", {west, cell_m, 0, north, 0, -cell_m}}};
  return spec;
}

// Writes the dataset (level-0 cell (x, y) at hill_height_m of its centre) to `dir`.
inline void write_generated_dataset(const std::string& dir, const GeneratedDataset& spec = {}) {
  Manifest m{.width = spec.width,
             .height = spec.height,
             .tile_size = spec.tile_size,
             .levels = spec.levels,
             .bits = 16,
             .scale = 0.01,
             .offset = 0,
             .min_m = 0,
             .max_m = spec.max_m,
             .cell_size_m = {spec.cell_size_m, spec.cell_size_m},
             .periodic = false,
             .extra = spec.extra};
  DatasetWriter writer(dir, m, true);
  TerrainInfo info = m.info("generated");
  for (int k = 0; k < m.levels; ++k) {
    const int lw = info.level_width(k), lh = info.level_height(k);
    for (int ty = 0; ty < info.tiles_y(k); ++ty)
      for (int tx = 0; tx < info.tiles_x(k); ++tx) {
        const int w = std::min(m.tile_size, lw - tx * m.tile_size), h = std::min(m.tile_size, lh - ty * m.tile_size);
        GreyImage heights{.width = w, .height = h, .bits = 16};
        heights.value.resize(std::size_t(w) * h);
        Image colors(w, h);
        for (int j = 0; j < h; ++j)
          for (int i = 0; i < w; ++i) {
            // Sample centre of level k in level-0 cells.
            double x = (tx * m.tile_size + i + 0.5) * (1 << k), y = (ty * m.tile_size + j + 0.5) * (1 << k);
            double metres = spec.height_m ? spec.height_m(x, y) : hill_height_m(x, y);
            heights.value[std::size_t(j) * w + i] = std::uint16_t(std::lround(metres / m.scale));
            auto* p = colors.pixel(i, j);
            p[0] = std::uint8_t(std::min(255.0, 40 + metres));
            p[1] = std::uint8_t(std::min(255.0, 90 + metres));
            p[2] = std::uint8_t(int(x + y) % 64 + 20);
          }
        writer.write_tile(k, tx, ty, heights, colors);
      }
  }
  writer.commit(m);
}

}  // namespace voxel::test
