#pragma once
// The tiles one view needs, pinned for the length of a render, and lock-free sampling over them.
//
// Before a render, pin_view() works out, for each map level, the depth range in which the sweep
// reads that level and the ground polygon the view covers in that range (the frustum between two
// depths), and loads only the tiles that polygon touches (plus a margin of two samples for
// bilinear neighbours). Sampling then is index arithmetic and a pointer per tile: no locks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "voxel/camera.hpp"
#include "voxel/quality.hpp"
#include "voxel/terrain.hpp"

namespace voxel {

struct LevelGrid {
  int level = 0;
  int w = 0, h = 0;            // samples in this level
  int tile_size = 1, tiles_x = 0, tiles_y = 0;
  int tile_shift = -1;         // log2(tile_size) when a power of two, else -1
  double inv_cell = 1;         // level samples per level-0 cell: 2^-level
  std::vector<const Tile*> tiles;  // tiles_y * tiles_x; null where the view does not reach
  std::int64_t wmask = -1, hmask = -1;  // w - 1 and h - 1 when both are powers of two, else -1
};

// floor() without a libm call (the hot loop reads a sample per column per depth step).
inline std::int64_t floor_to_int(double v) {
  std::int64_t t = std::int64_t(v);
  return t - (v < double(t));
}

// A sample read: height in cells and colour.
struct Sample {
  float z;
  Rgb color;
};

class PinnedView {
 public:
  // `level_for_depth` must be what the sweep will use. Loads tiles through terrain.tile().
  // `samples_per_side` is the supersampling n: the sweep's focal length is n * F.
  PinnedView(const Terrain& terrain, const Camera& camera, const View& view, const Quality& quality,
             double exaggeration, int samples_per_side);

  const TerrainInfo& info() const { return *info_; }
  bool periodic() const { return info_->periodic; }
  int levels() const { return int(grids_.size()); }
  std::size_t tiles_pinned() const { return pinned_.size(); }
  double z_of(std::uint16_t code) const { return z_scale_ * code + z_offset_; }
  double z_max() const { return z_max_; }
  double z_min() const { return z_min_; }

  // Level the sweep reads at depth d: floor(log2(d / (n F)) + lod_bias), clamped to the pyramid.
  int level_for_depth(double d) const {
    if (lod_bias_ < -1e6) return 0;
    double l = std::log2(d * inv_focal_) + lod_bias_;
    if (!(l >= 1)) return 0;
    int k = int(l);
    return k < int(grids_.size()) ? k : int(grids_.size()) - 1;
  }

  // Nearest sample at a level-0 point; false where there is no terrain (outside a non-periodic map).
  bool nearest(int level, double x, double y, Sample& out) const {
    if (!info_->periodic && !(x >= 0 && y >= 0 && x < info_->width && y < info_->height)) return false;
    const double s = grids_[level].inv_cell;
    std::uint16_t code;
    if (!fetch(level, floor_to_int(x * s), floor_to_int(y * s), code, out.color)) return false;
    out.z = float(z_scale_ * code + z_offset_);
    return true;
  }
  // Bilinear between sample centres at a level-0 point (heights and colours); false outside.
  bool bilinear(int level, double x, double y, Sample& out) const;
  // Exact surface: bilinear at level 0 in double precision (reference).
  bool exact(double x, double y, double& z, double rgb[3]) const;
  // Lipschitz constant of the bilinear level-0 surface over the pinned tiles, in cells per cell:
  // an upper bound of |grad z| that lets the reference march step without missing a crossing.
  // Valid after build_slope_blocks().
  double lipschitz() const;
  // Local slope bounds for the reference march: after build_slope_blocks(), local_lipschitz(x, y)
  // bounds |grad z| within kSlopeBlock cells of (x, y) (the 3 x 3 blocks around it).
  static constexpr int kSlopeBlock = 8;
  void build_slope_blocks();
  double local_lipschitz(double x, double y) const;

 private:
  // Reads sample (i, j) of a level: wrapped on periodic maps, false outside others.
  bool fetch(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const {
    const LevelGrid& g = grids_[level];
    if (info_->periodic) {
      if (g.wmask >= 0) {
        i &= g.wmask;
        j &= g.hmask;
      } else {
        i %= g.w;
        if (i < 0) i += g.w;
        j %= g.h;
        if (j < 0) j += g.h;
      }
    } else if (i < 0 || j < 0 || i >= g.w || j >= g.h) {
      return false;
    }
    int tx, ty, li, lj;
    if (g.tile_shift >= 0) {
      tx = int(i >> g.tile_shift);
      ty = int(j >> g.tile_shift);
      li = int(i & (g.tile_size - 1));
      lj = int(j & (g.tile_size - 1));
    } else {
      tx = int(i / g.tile_size);
      ty = int(j / g.tile_size);
      li = int(i - std::int64_t(tx) * g.tile_size);
      lj = int(j - std::int64_t(ty) * g.tile_size);
    }
    const Tile* t = g.tiles[std::size_t(ty) * g.tiles_x + tx];
    if (!t) return fetch_fallback(level, i, j, code, color);
    const std::size_t k = std::size_t(lj) * t->w + li;
    code = t->code[k];
    color = t->color[k];
    return true;
  }
  // A sample outside what was pinned for its level (rounding at a level boundary): the coarsest level.
  bool fetch_fallback(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const;
  bool fetch_clamped(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const;
  void pin_level(const Terrain& terrain, int k, double d0, double d1, const Camera& camera, const View& view);
  void pin_all(const Terrain& terrain, int k);

  const TerrainInfo* info_;
  std::vector<LevelGrid> grids_;
  std::vector<std::shared_ptr<const Tile>> pinned_;
  double z_scale_ = 1, z_offset_ = 0, z_max_ = 0, z_min_ = 0;
  double inv_focal_ = 1, lod_bias_ = 0;
  int blocks_x_ = 0, blocks_y_ = 0;
  std::vector<float> block_slope_;  // per block: the 3 x 3 neighbourhood's slope bound
};

inline bool PinnedView::fetch_clamped(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const {
  if (!info_->periodic) {
    const LevelGrid& g = grids_[level];
    i = std::clamp<std::int64_t>(i, 0, g.w - 1);
    j = std::clamp<std::int64_t>(j, 0, g.h - 1);
  }
  return fetch(level, i, j, code, color);
}

inline bool PinnedView::bilinear(int level, double x, double y, Sample& out) const {
  if (!info_->periodic && (x < 0 || y < 0 || x >= info_->width || y >= info_->height)) return false;
  const double s = grids_[level].inv_cell;
  const double u = x * s - 0.5, v = y * s - 0.5;
  const std::int64_t i = floor_to_int(u), j = floor_to_int(v);
  const float ax = float(u - double(i)), ay = float(v - double(j));
  std::uint16_t c00, c10, c01, c11;
  Rgb k00, k10, k01, k11;
  if (!fetch_clamped(level, i, j, c00, k00) || !fetch_clamped(level, i + 1, j, c10, k10) ||
      !fetch_clamped(level, i, j + 1, c01, k01) || !fetch_clamped(level, i + 1, j + 1, c11, k11))
    return false;
  const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
  out.z = float(z_of(0) + z_scale_ * (w00 * c00 + w10 * c10 + w01 * c01 + w11 * c11));
  auto mix = [&](std::uint8_t a, std::uint8_t b, std::uint8_t c, std::uint8_t d) {
    return std::uint8_t(w00 * a + w10 * b + w01 * c + w11 * d + 0.5f);
  };
  out.color = {mix(k00.r, k10.r, k01.r, k11.r), mix(k00.g, k10.g, k01.g, k11.g), mix(k00.b, k10.b, k01.b, k11.b)};
  return true;
}

}  // namespace voxel
