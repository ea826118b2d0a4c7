#pragma once
// Textured hills for the tests that compare two ways of sweeping the same view (the AVX2 loop
// against the scalar one, skipped steps against none): a height and a colour per level-0 sample,
// in one array or in tiles over several levels, periodic or bounded, with nodata holes if asked.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "test_terrain.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel::test {

// Heights 5-75 m (code = metres * 256); code 0 (nodata where a terrain says so) in holes.
inline std::uint16_t hill_code(std::int64_t i, std::int64_t j, int side, bool holes = false) {
  if (holes && (i / 7 + j / 5) % 23 == 0) return 0;
  return std::uint16_t(std::lround(rolling_hill_m(i, j, side) * 256));
}
inline Rgb hill_color(std::int64_t i, std::int64_t j) {
  return {std::uint8_t(i * 13 % 256), std::uint8_t(j * 7 % 256), std::uint8_t((i + j) * 3 % 256)};
}

// The hills in tiles of `tile` samples over four levels (level k samples the hills at (i 2^k, j 2^k)).
class TiledHills final : public Terrain {
 public:
  TiledHills(int w, int h, bool periodic, int tile = 64, bool holes = false) : tile_(tile), holes_(holes) {
    info_.name = "tiled-hills";
    info_.width = w;
    info_.height = h;
    info_.tile_size = tile;
    info_.levels = 4;
    info_.periodic = periodic;
    info_.scale = 1.0 / 256;
    info_.min_m = 0;
    info_.max_m = 80;
    if (holes) info_.nodata_code = 0;
  }
  const TerrainInfo& info() const override { return info_; }
  std::shared_ptr<const Tile> tile(int level, int tx, int ty) const override {
    auto t = std::make_shared<Tile>();
    t->w = std::min(tile_, info_.level_width(level) - tx * tile_);
    t->h = std::min(tile_, info_.level_height(level) - ty * tile_);
    for (int r = 0; r < t->h; ++r)
      for (int c = 0; c < t->w; ++c) {
        const std::int64_t i = std::int64_t(tx * tile_ + c) << level, j = std::int64_t(ty * tile_ + r) << level;
        t->code.push_back(hill_code(i, j, info_.width, holes_));
        t->color.push_back(hill_color(i, j));
      }
    return t;
  }

 private:
  TerrainInfo info_;
  int tile_;
  bool holes_;
};

// The hills in one array (a single-tile map).
inline std::shared_ptr<Terrain> hills_in_one_array(int w, int h, bool periodic) {
  std::vector<std::uint16_t> codes;
  std::vector<Rgb> colors;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      codes.push_back(hill_code(i, j, w));
      colors.push_back(hill_color(i, j));
    }
  return make_memory_terrain(w, h, std::move(codes), std::move(colors), 1.0 / 256, 0.0, periodic, "hills");
}

// The hills on the four layouts a sweep reads: one array or tiles, each periodic and bounded (the
// bounded tiles with nodata holes if asked).
struct HillLayouts {
  explicit HillLayouts(bool holes_in_bounded_tiles)
      : periodic_tiles(512, 512, true), bounded_tiles(600, 450, false, 64, holes_in_bounded_tiles) {}
  std::vector<const Terrain*> all() const {
    return {periodic_array.get(), bounded_array.get(), &periodic_tiles, &bounded_tiles};
  }
  std::shared_ptr<Terrain> periodic_array = hills_in_one_array(256, 256, true);
  std::shared_ptr<Terrain> bounded_array = hills_in_one_array(300, 220, false);
  TiledHills periodic_tiles, bounded_tiles;
};

}  // namespace voxel::test
