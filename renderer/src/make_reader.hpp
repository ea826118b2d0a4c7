#pragma once
// The reader factory of the sweep (sweep.cpp): which reader (sampler.hpp) reads a depth step's
// ground line across a strip, and over which of its columns.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "ground_line.hpp"
#include "level_view.hpp"
#include "sampler.hpp"

namespace voxel {

// Columns [k0, k1) of [0, n) where lo <= x0 + k dx < hi (a margin of rounding aside).
inline void clip(double x0, double dx, double lo, double hi, int n, int& k0, int& k1) {
  auto column = [n](double k) { return !(k > 0) ? 0 : k >= n ? n : int(std::ceil(k)); };
  if (dx == 0) {
    if (!(x0 >= lo && x0 < hi)) k1 = k0;
    return;
  }
  double a = (lo - x0) / dx, b = (hi - x0) / dx;
  if (dx < 0) std::swap(a, b);
  k0 = std::max(k0, column(a));
  k1 = std::min(k1, column(b));
}

// A tiled level's columns [k0, k1) in runs under the same tiles (tile_runs), each handed to
// sweep(reader, a, b): a run whose texels all lie in one pinned tile with a OneTileReader, others
// (a bilinear read across a tile edge, a tile the view did not pin) with the TileReader. `shift`
// is the column of the reader's sample 0 (a non-periodic line starts at its first clipped column).
template <class Tiles, class Sweep>
void tile_by_tile(const Tiles& tiles, int shift, int k0, int k1, Sweep& sweep) {
  auto at_columns = [shift](const auto& reader) {
    if constexpr (Tiles::kWraps)
      return reader;  // (periodic lines are not clipped: shift 0)
    else
      return Shifted<std::decay_t<decltype(reader)>>{reader, shift};
  };
  tile_runs(tiles, k0 - shift, k1 - shift, [&](int a, int b, const TileCells& cells) {
    const std::size_t t = tile_index(tiles, cells);
    if (cells.one_tile() && tiles.tiles[t])
      sweep(at_columns(one_tile_reader(tiles, t)), a + shift, b + shift);
    else
      sweep(at_columns(tiles), a + shift, b + shift);
  });
}

// The TileReader of a tiled level's line.
template <bool kBilinear, bool kPeriodic>
TileReader<kBilinear, kPeriodic> tile_reader(const PinnedView& terrain, int level, const FixedLine& line) {
  const LevelGrid& g = terrain.grid(level);
  return {{line, g.w, g.h}, &terrain, level, g.texel_tiles.data(), g.texel_stride.data(), g.box, g.tile_shift};
}

// The readers of the ground line g of `level` over a strip's columns [0, columns), the cheapest
// the level's layout allows, each handed to sweep(reader, k0, k1) with the columns it reads:
// - periodic, power-of-two sides, line within the fixed-point range: a level in one array with a
//   WrapReader, every column; a tiled one tile by tile (tile_by_tile);
// - non-periodic: only the columns over the map, a level in one array with a ClampReader, a tiled
//   one tile by tile (no call when no column is over the map);
// - anything else (a periodic level whose sides are not powers of two, a line wider than the
//   fixed-point range, a level in neither layout): the AnyReader, every column.
template <bool kBilinear, class Sweep>
void make_reader(const PinnedView& terrain, int level, const GroundLine& g, int columns, Sweep&& sweep) {
  const LevelGrid& grid = terrain.grid(level);
  const bool tiled = !grid.texels && grid.tile_shift >= 0;
  const bool in_arrays = grid.texels || tiled;
  const double span_x = std::abs(g.dx) * columns, span_y = std::abs(g.dy) * columns;
  constexpr double kRange = 1073741824.0;  // 2^30 samples: fixed point and int64 stay in range
  if (terrain.periodic() && grid.wmask >= 0 && in_arrays && span_x < kRange && span_y < kRange) {
    // Start reduced into the map, then moved by whole periods so that the line is >= 0.
    auto reduce = [](double x0, double dx, double span, double w) {
      x0 -= w * std::floor(x0 / w);
      return x0 + w * std::ceil((dx < 0 ? span : 0) / w);
    };
    const FixedLine line({reduce(g.x0, g.dx, span_x, grid.w), reduce(g.y0, g.dy, span_y, grid.h), g.dx, g.dy});
    if (grid.texels)
      sweep(WrapReader<kBilinear>{line, grid.texels, grid.w_shift, grid.wmask, grid.hmask}, 0, columns);
    else
      tile_by_tile(tile_reader<kBilinear, true>(terrain, level, line), 0, 0, columns, sweep);
  } else if (!terrain.periodic() && in_arrays) {
    int k0 = 0, k1 = columns;
    const double lo = kBilinear ? -1 : 0;
    clip(g.x0, g.dx, lo, grid.w, columns, k0, k1);
    clip(g.y0, g.dy, lo, grid.h, columns, k0, k1);
    if (k0 >= k1) return;
    // Sample 0 at the first clipped column, kClampPad samples to the right and down.
    const FixedLine line({g.x0 + k0 * g.dx + kClampPad, g.y0 + k0 * g.dy + kClampPad, g.dx, g.dy});
    if (grid.texels)
      sweep(Shifted<ClampReader<kBilinear>>{{line, grid.texels, grid.w, grid.h}, k0}, k0, k1);
    else
      tile_by_tile(tile_reader<kBilinear, false>(terrain, level, line), k0, k0, k1, sweep);
  } else {
    sweep(AnyReader<kBilinear>{g, &terrain, level}, 0, columns);
  }
}

}  // namespace voxel
