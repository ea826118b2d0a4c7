#pragma once
// The tiles one view needs, pinned for the length of a render, and lock-free sampling over them.
//
// Before a render, the constructor works out, for each map level, the depth range in which the
// sweep reads that level and the ground polygon the view covers in that range (the frustum between
// two depths), and lists only the tiles that polygon touches (plus a margin of two samples for
// bilinear neighbours). The render then pins them in the form it reads: decoded tiles for the exact
// surface (pin_tiles), packed texels for the sweep (pin_texels). Sampling then is index arithmetic
// and a pointer per tile: no locks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "voxel/core/thread_pool.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/terrain.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

// The tiles of a level that a view's tables hold: tile columns x0 .. x0 + w - 1 and rows y0 ..
// y0 + h - 1, modulo the level's tiles_x and tiles_y (on a periodic map a box may cross the seam),
// the smallest such box around the tiles the view wants, so that a view's tables grow with what it
// reads, not with the dataset. slot() is the one index into them; a tile outside the box has the
// last slot, which stays null: it reads as a tile the view did not pin.
struct TileBox {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  int tiles_x = 0, tiles_y = 0;  // the level's
  std::size_t slots() const { return std::size_t(w) * h + 1; }
  // Tile (tx, ty) of the level, tx in [0, tiles_x) and ty in [0, tiles_y). How a box across the
  // seam is undone: `any` for every map; `none` for bounded maps, whose boxes never cross it (an
  // offset below x0 compares as outside); `pow2` for periodic maps with power-of-two tile counts.
  enum class Seam { any, none, pow2 };
  template <Seam kSeam = Seam::any>
  std::size_t slot(int tx, int ty) const {
    int dx = tx - x0, dy = ty - y0;
    if constexpr (kSeam == Seam::any) {
      dx += dx < 0 ? tiles_x : 0;
      dy += dy < 0 ? tiles_y : 0;
    } else if constexpr (kSeam == Seam::pow2) {
      dx &= tiles_x - 1;
      dy &= tiles_y - 1;
    }
    return unsigned(dx) < unsigned(w) && unsigned(dy) < unsigned(h) ? std::size_t(dy) * w + dx : std::size_t(w) * h;
  }
};

struct LevelGrid {
  int level = 0;
  int w = 0, h = 0;  // samples in this level
  int tile_size = 1, tiles_x = 0, tiles_y = 0;
  int tile_shift = -1;                  // log2(tile_size) when a power of two, else -1
  double inv_cell = 1;                  // level samples per level-0 cell: 2^-level
  TileBox box;                          // what the per-tile tables below hold (box.slot(tx, ty))
  std::vector<const Tile*> tiles;       // per slot, after pin_tiles(); null where not pinned
  std::int64_t wmask = -1, hmask = -1;  // w - 1 and h - 1 when both are powers of two, else -1
  const Tile* single = nullptr;         // the level's only tile, when it has one (pinned)
  // The sweep's packed samples (texel.hpp), after PinnedView::pin_texels().
  std::vector<const Texel*> texel_tiles;  // per tile like `tiles`; null where not pinned
  std::vector<int> texel_stride;          // per tile: its width (edge tiles may be narrower)
  const Texel* texels = nullptr;          // the whole level, when one tile holds it
  int w_shift = -1;                       // log2(w) when the level is one tile of power-of-two sides
  // Per tile like `tiles`: its blocks' highest codes (PackedTile::code_max); null where not pinned.
  std::vector<const float*> code_max;
  std::vector<const float*> code_min;    // their lowest codes (PackedTile::code_min), likewise
  std::vector<const float*> code_slope;  // their neighbour differences (PackedTile::code_slope)
  bool code_blocks = false;              // the blocks lie on a global 16-sample grid (PinnedView::max_code)
  bool one_tile() const { return tiles_x == 1 && tiles_y == 1; }  // the level is one tile
};

// floor() without a libm call (the sweep's general reader converts a position per column).
inline std::int64_t floor_to_int(double v) {
  std::int64_t t = std::int64_t(v);
  return t - (v < double(t));
}

// How a view loads and packs its tiles: on up to `threads` threads of the shared pool (0: every
// usable CPU) at the render's priority. A view over tiles not yet in memory spends most of its
// time there (a store read or a PNG decode, then the packing), tile by tile independent work.
struct TileLoading {
  int threads = 1;
  JobPriority priority = JobPriority::interactive;
};

class PinnedView {
 public:
  // `level_for_depth` must be what the sweep will use. Lists the tiles the view reads; `terrain`
  // must outlive the view. `samples_per_side` is the supersampling n: the sweep's focal length is n * F.
  PinnedView(const Terrain& terrain, const Camera& camera, const View& view, const Quality& quality,
             double exaggeration, int samples_per_side, TileLoading loading = {});

  const TerrainInfo& info() const { return *info_; }
  bool periodic() const { return info_->periodic; }
  int levels() const { return int(grids_.size()); }
  std::size_t tiles_pinned() const { return wanted_.size(); }
  // Entries of the per-tile tables over all levels (LevelGrid::box): bounded by the tiles the view
  // wants, whatever the dataset's size.
  std::size_t table_slots() const;
  double z_of(std::uint16_t code) const { return z_scale_ * code + z_offset_; }
  double z_max() const { return z_max_; }
  double z_min() const { return z_min_; }
  // The dataset's base, in cells: the sea level when water is shown, else its lowest height
  // (min_m). Seen from outside, a non-periodic map's walls go down to it (map_edge.hpp).
  double z_base() const { return map_.has_sea ? z_offset_ + z_scale_ * map_.sea_code : z_min_; }

  // Level the sweep reads at depth d: floor(log2(d / (n F)) + lod_bias), clamped to the pyramid.
  int level_for_depth(double d) const {
    if (lod_bias_ < -1e6) return 0;
    double l = std::log2(d * inv_focal_) + lod_bias_;
    if (!(l >= 1)) return 0;
    if (!(l < double(grids_.size()))) return int(grids_.size()) - 1;  // also +inf: no conversion
    return int(l);
  }

  // With a tolerance (issue 28), the level a skip of `step` cells from depth d reads: from the
  // mean of the log2 of the columns' spacing (d / F) and of the step, with the lod bias; never
  // finer than `level` (level_for_depth(d)) nor more than kStepLevels coarser (the constructor
  // pins each level that much nearer).
  static constexpr int kStepLevels = 1;
  int level_for_step(int level, double d, double step) const {
    if (lod_bias_ < -1e6) return level;
    const double l = 0.5 * (std::log2(d * inv_focal_) + std::log2(step)) + lod_bias_;
    const int top = std::min(level + kStepLevels, int(grids_.size()) - 1);
    if (!(l >= double(level + 1)) || top <= level) return level;  // also NaN and -inf
    return l < double(top) ? int(l) : top;
  }
  const LevelGrid& grid(int level) const { return grids_[level]; }

  // Water (issue 10): the sea level in metres (unset: none) and the water colour; sets the code
  // mapping of the packed texels and of exact(). Nodata marked as sea lies at the sea level, or
  // at the dataset's lowest height (min_m) without one. Call before pin_texels().
  void set_water(std::optional<double> sea_level_m, Rgb water);
  const TexelMap& texel_map() const { return map_; }
  // Loads the listed tiles for exact(), the slope bounds and fetches (the reference's surface).
  void pin_tiles();
  // Loads the listed tiles' packed texels for the sweep (Terrain::texels: a dataset maps them from
  // its texel store; other terrains pack them once per tile and map).
  void pin_texels();
  // Texel (i, j) of a level, any indices: wrapped on periodic maps, false outside others (the
  // sweep's path for tiled levels; single-tile levels are read directly from grid().texels).
  // Null where there is no terrain; else a pointer into the pinned tile, valid for the render.
  const Texel* texel_at(int level, std::int64_t i, std::int64_t j) const {
    const LevelGrid& g = grids_[level];
    if (!wrap_or_reject(g, i, j)) return nullptr;
    if (g.texels) return g.texels + (std::size_t(j) * g.w + std::size_t(i));
    auto [tx, ty, li, lj] = split(g, i, j);
    const std::size_t k = g.box.slot(tx, ty);
    const Texel* t = g.texel_tiles[k];
    if (!t) return texel_fallback(level, i, j);
    return t + (std::size_t(lj) * g.texel_stride[k] + li);
  }
  // As texel_at, with indices outside a non-periodic map clamped to its edge.
  const Texel* texel_clamped(int level, std::int64_t i, std::int64_t j) const {
    if (!info_->periodic) {
      const LevelGrid& g = grids_[level];
      i = std::clamp<std::int64_t>(i, 0, g.w - 1);
      j = std::clamp<std::int64_t>(j, 0, g.h - 1);
    }
    return texel_at(level, i, j);
  }

  // The highest code among a level's samples [i0, i1] x [j0, j1] (any indices: wrapped on
  // periodic maps, clamped to others), from the pinned tiles' block maxima: an upper bound of
  // every code the sweep can read there (a margin of a block), +inf where a tile is not pinned
  // (its reads fall back to another level) or the blocks do not lie on the 16-sample grid.
  float max_code(int level, std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1) const;
  // The lowest and highest code among the same samples, from the blocks' minima and maxima: a
  // range that holds every code the sweep can read there; {-inf, +inf} where max_code is +inf.
  // `slope`: the largest neighbour difference there (PackedTile::code_slope); +inf with max_code.
  struct CodeRange {
    float lo, hi, slope;
  };
  CodeRange code_range(int level, std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1) const;

  // Exact surface: bilinear at level 0 in double precision (reference); max(terrain, sea) in the
  // water colour where the sea is above. A cell with a nodata corner is no surface (false), or
  // flat water when nodata is sea; `in_nodata` (if given) tells such cells, where the surface is
  // discontinuous at the cell's edge and the march must take short steps.
  bool exact(double x, double y, double& z, double rgb[3], bool* in_nodata = nullptr) const;
  // Lipschitz constant of the bilinear level-0 surface over the pinned tiles, in cells per cell:
  // an upper bound of |grad z| that lets the reference march step without missing a crossing.
  // Valid after build_slope_blocks().
  double lipschitz() const;
  // Local slope bounds for the reference march: after build_slope_blocks(), local_lipschitz(x, y)
  // bounds |grad z| within kSlopeBlock cells of (x, y) (the 3 x 3 blocks around it).
  static constexpr int kSlopeBlock = 8;
  void build_slope_blocks();
  // Blocks kept by build_slope_blocks(): a box around the pinned level-0 tiles, not the level.
  std::size_t slope_blocks_kept() const { return block_slope_.size(); }
  double local_lipschitz(double x, double y) const;

 private:
  // Reads sample (i, j) of a level: wrapped on periodic maps, false outside others.
  bool fetch(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const {
    const LevelGrid& g = grids_[level];
    if (!wrap_or_reject(g, i, j)) return false;
    if (g.single) {  // one tile holds the whole level: no tile arithmetic
      const std::size_t k = std::size_t(j) * g.single->w + std::size_t(i);
      code = g.single->code[k];
      color = g.single->color[k];
      return true;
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
    const Tile* t = g.tiles[g.box.slot(tx, ty)];
    if (!t) return fetch_fallback(level, i, j, code, color);
    const std::size_t k = std::size_t(lj) * t->w + li;
    code = t->code[k];
    color = t->color[k];
    return true;
  }
  bool wrap_or_reject(const LevelGrid& g, std::int64_t& i, std::int64_t& j) const {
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
      return true;
    }
    return i >= 0 && j >= 0 && i < g.w && j < g.h;
  }
  struct TileIndex {
    int tx, ty, li, lj;
  };
  static TileIndex split(const LevelGrid& g, std::int64_t i, std::int64_t j) {
    if (g.tile_shift >= 0)
      return {int(i >> g.tile_shift), int(j >> g.tile_shift), int(i & (g.tile_size - 1)), int(j & (g.tile_size - 1))};
    const int tx = int(i / g.tile_size), ty = int(j / g.tile_size);
    return {tx, ty, int(i - std::int64_t(tx) * g.tile_size), int(j - std::int64_t(ty) * g.tile_size)};
  }
  const Texel* texel_fallback(int level, std::int64_t i, std::int64_t j) const;
  // Calls visit(tile index k, block index b) for every block holding a sample of [i0, i1] x
  // [j0, j1] (as max_code takes them); false, having stopped, where a block is not known.
  template <class Visit>
  bool for_each_block(int level, std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1, Visit visit) const;
  // A sample outside what was pinned for its level (rounding at a level boundary): the coarsest level.
  bool fetch_fallback(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const;
  bool fetch_clamped(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const;
  // want_level() and want_all() list the tiles a view reads, in wanted_ (sorted, each once).
  struct Wanted {
    int level, ty, tx;
    auto operator<=>(const Wanted&) const = default;
  };
  void want_level(int k, double d0, double d1, const Camera& camera, const View& view);
  void want_all(int k);
  // Sets each level's box around its wanted tiles and sizes its tables (all null).
  void size_tables();
  // Runs load(i) for every wanted tile on the view's threads; the error of the first failing tile
  // (wanted order) is rethrown after all finished.
  void load_wanted(const std::function<void(int)>& load) const;

  const Terrain* terrain_;
  const TerrainInfo* info_;
  TexelMap map_;
  std::vector<LevelGrid> grids_;
  std::vector<Wanted> wanted_;
  std::vector<std::shared_ptr<const Tile>> pinned_;
  std::vector<std::shared_ptr<const PackedTile>> packed_;
  bool tiles_pinned_ = false, texels_pinned_ = false;
  TileLoading loading_;
  double z_scale_ = 1, z_offset_ = 0, z_max_ = 0, z_min_ = 0;
  double inv_focal_ = 1, lod_bias_ = 0;
  int blocks_x_ = 0, blocks_y_ = 0;
  TileBox slope_box_;               // the blocks kept in block_slope_ (build_slope_blocks)
  std::vector<float> block_slope_;  // per block of the box: the 3 x 3 neighbourhood's slope bound
};

inline bool PinnedView::fetch_clamped(int level, std::int64_t i, std::int64_t j, std::uint16_t& code,
                                      Rgb& color) const {
  if (!info_->periodic) {
    const LevelGrid& g = grids_[level];
    i = std::clamp<std::int64_t>(i, 0, g.w - 1);
    j = std::clamp<std::int64_t>(j, 0, g.h - 1);
  }
  return fetch(level, i, j, code, color);
}

}  // namespace voxel
