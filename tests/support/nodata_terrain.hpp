#pragma once
// A terrain in memory with a nodata code and a chosen cell size, for the issue 10 render tests.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "voxel/render/pyramid_rule.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel::test {

// A terrain in memory with a nodata code, its pyramid built by the shared rule (a coarse sample
// is nodata only when all its children are), as a dataset's would be. One tile per level; scale 1 m
// per code, offset 0.
class NodataTerrain : public Terrain {
 public:
  NodataTerrain(int w, int h, std::vector<std::uint16_t> codes, std::vector<Rgb> colors, int nodata, bool sea,
                double cell_size_m = 1, bool georeferenced = false) {
    info_.name = "nodata";
    info_.width = w;
    info_.height = h;
    info_.tile_size = std::max(w, h);
    info_.nodata_code = nodata;
    info_.nodata_is_sea = sea;
    info_.cell_size_m = cell_size_m;
    info_.georeferenced = georeferenced;
    double lo = 1e300, hi = -1e300;
    for (auto c : codes)
      if (c != nodata) lo = std::min(lo, double(c)), hi = std::max(hi, double(c));
    info_.min_m = lo;
    info_.max_m = hi;
    auto t = std::make_shared<Tile>();
    *t = {w, h, std::move(codes), std::move(colors)};
    levels_.push_back(t);
    while (levels_.back()->w > 1 || levels_.back()->h > 1) {
      const Tile& f = *levels_.back();
      auto c = std::make_shared<Tile>();
      c->w = (f.w + 1) / 2;
      c->h = (f.h + 1) / 2;
      c->code.assign(std::size_t(c->w) * c->h, std::uint16_t(nodata));
      c->color.assign(c->code.size(), Rgb{});
      downsample_2x2(
          f.w, f.h, [&](std::size_t k) { return f.code[k] != nodata; },
          [&](std::size_t k, const std::size_t* child, int n) {
            if (n == 0) return;
            double z = 0, r = 0, g = 0, b = 0;
            for (int m = 0; m < n; ++m) {
              z += f.code[child[m]];
              r += f.color[child[m]].r, g += f.color[child[m]].g, b += f.color[child[m]].b;
            }
            c->code[k] = std::uint16_t(std::lround(z / n));
            c->color[k] = {std::uint8_t(std::lround(r / n)), std::uint8_t(std::lround(g / n)),
                           std::uint8_t(std::lround(b / n))};
          });
      levels_.push_back(c);
    }
    info_.levels = int(levels_.size());
  }
  const TerrainInfo& info() const override { return info_; }
  std::shared_ptr<const Tile> tile(int level, int, int) const override { return levels_.at(level); }

 private:
  TerrainInfo info_;
  std::vector<std::shared_ptr<const Tile>> levels_;
};

}  // namespace voxel::test
