#pragma once
// The sweep's readers: the texel under column k of a ground line (ground_line.hpp), nearest or
// bilinear, in the cheapest addressing the level allows. A reader is made per depth step and strip
// and called once per column; make_reader() (make_reader.hpp) picks it for the level's layout.
//
// Numbers: positions are level samples in 32.32 fixed point, x0 + k dx (one multiply-add a column,
// exact: no drift over the line). Before the conversion the line is brought into range: on a
// periodic map its start is reduced into the map and moved so that the whole line is >= 0 (then
// truncation is floor), on other maps the columns are clipped to those over the map and the
// positions carry kClampPad; a line that would still leave +-2^30 samples (a fov near 180 degrees
// at the draw distance limit) takes the general reader, in double, which clamps before converting.
// So no conversion overflows for any valid camera.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "ground_line.hpp"
#include "level_view.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

// A sample as the sweep sees it: a height code now, a colour only when it is wanted (without
// blending, when a span is drawn: a column draws on a minority of its depth steps, and a bilinear
// colour is most of a bilinear read; blending, at every step: columns.hpp).
inline Pixel color_of(const Texel& t) { return t.color; }

// A bilinear read: the four texels (a b on the upper row, c d below; pointers into pinned tiles,
// valid for the render) and the weights ax, ay in [0, 1]. The height is blended in float (codes
// < 2^16: error < 1e-2 code), the colour on demand with weights in 1/256 steps.
struct Bilerp {
  const Texel *a, *b, *c, *d;
  float ax, ay, code;
  Bilerp() = default;
  Bilerp(const Texel* a_, const Texel* b_, const Texel* c_, const Texel* d_, float ax_, float ay_)
      : a(a_), b(b_), c(c_), d(d_), ax(ax_), ay(ay_) {
    const float top = a->code + (b->code - a->code) * ax, bottom = c->code + (d->code - c->code) * ax;
    code = top + (bottom - top) * ay;
  }
};
[[gnu::always_inline]] inline Pixel color_of(const Bilerp& s) {
  // Weights of 1/256 cell whose four products sum to 65536: one rounding per channel.
  const std::uint32_t wx = std::uint32_t(s.ax * 256.0f), wy = std::uint32_t(s.ay * 256.0f);
  const std::uint32_t w00 = (256 - wx) * (256 - wy), w10 = wx * (256 - wy), w01 = (256 - wx) * wy, w11 = wx * wy;
  Pixel out = 0;
  for (int shift = 0; shift < 24; shift += 8) {
    auto ch = [shift](const Texel* t) { return t->color >> shift & 255; };
    out |= ((w00 * ch(s.a) + w10 * ch(s.b) + w01 * ch(s.c) + w11 * ch(s.d) + 32768) >> 16) << shift;
  }
  return out;
}

// Column positions of a ground line in 32.32 fixed point: integer sample index and fraction.
struct FixedLine {
  static constexpr double kOne = 4294967296.0;  // 32.32
  std::int64_t x0, y0, dx, dy;
  explicit FixedLine(const GroundLine& l)
      : x0(std::int64_t(l.x0 * kOne)),
        y0(std::int64_t(l.y0 * kOne)),
        dx(std::int64_t(l.dx * kOne)),
        dy(std::int64_t(l.dy * kOne)) {}
  void at(int k, std::int64_t& i, std::int64_t& j, float& ax, float& ay) const {
    const std::int64_t x = x0 + k * dx, y = y0 + k * dy;
    i = x >> 32;
    j = y >> 32;
    ax = float(std::uint32_t(x)) * float(1.0 / kOne);
    ay = float(std::uint32_t(y)) * float(1.0 / kOne);
  }
};

// The samples of a bounded (non-periodic) level's line are offset by this many samples, added
// where the line is made (make_reader) and taken off before the clamp to the map's edge, so that
// the conversion, which truncates towards zero, is floor for every position down to -kClampPad:
// clipped columns reach -1 (a bilinear read's left or upper texel off the edge) and rounding at
// the clip a little further.
inline constexpr int kClampPad = 2;
inline std::int64_t clamp_index(std::int64_t i, std::int64_t n) { return std::clamp<std::int64_t>(i, 0, n - 1); }

// Column k's level sample (i, j) and its bilinear fractions, less kClampPad where
// Reader::kPadded: the one place a reader's line becomes texel coordinates.
template <class Reader>
[[gnu::always_inline]] inline void sample_cell(const Reader& r, int k, std::int64_t& i, std::int64_t& j, float& ax,
                                               float& ay) {
  r.line.at(k, i, j, ax, ay);
  if constexpr (Reader::kPadded) {
    i -= kClampPad;
    j -= kClampPad;
  }
}

// The read every fixed-point reader below makes for column k: its level sample (i, j), less
// kClampPad where Reader::kPadded, and the texel there (nearest) or the four from there (bilinear)
// through r.at(i, j); false where at() finds none (Reader::kMayMiss: a tile the view did not pin).
template <class Reader, class Sample>
[[gnu::always_inline]] inline bool read_column(const Reader& r, int k, Sample& out) {
  std::int64_t i, j;
  float ax, ay;
  sample_cell(r, k, i, j, ax, ay);
  if constexpr (std::is_same_v<Sample, Bilerp>) {
    const Texel *a = r.at(i, j), *b = r.at(i + 1, j), *c = r.at(i, j + 1), *d = r.at(i + 1, j + 1);
    if constexpr (Reader::kMayMiss)
      if (!a || !b || !c || !d) return false;
    out = Bilerp(a, b, c, d, ax, ay);
  } else {
    const Texel* t = r.at(i, j);
    if constexpr (Reader::kMayMiss)
      if (!t) return false;
    out = *t;
  }
  return true;
}

// A periodic level in one array with power-of-two sides: indices wrap by masking.
template <bool kBilinear>
struct WrapReader {
  using Sample = std::conditional_t<kBilinear, Bilerp, Texel>;
  static constexpr bool kPadded = false, kMayMiss = false;
  FixedLine line;
  const Texel* texels;
  int shift;  // log2(w)
  std::int64_t wmask, hmask;
  const Texel* at(std::int64_t i, std::int64_t j) const { return texels + ((j & hmask) << shift | (i & wmask)); }
  bool operator()(int k, Sample& out) const { return read_column(*this, k, out); }
};

// A non-periodic level in one array, columns clipped to the map: indices clamped to the edge
// (bilinear reads repeat the edge samples; the clamp also keeps rounding at the clip in bounds).
template <bool kBilinear>
struct ClampReader {
  using Sample = std::conditional_t<kBilinear, Bilerp, Texel>;
  static constexpr bool kPadded = true, kMayMiss = false;
  FixedLine line;
  const Texel* texels;
  std::int64_t w, h;
  const Texel* at(std::int64_t i, std::int64_t j) const { return texels + (clamp_index(j, h) * w + clamp_index(i, w)); }
  bool operator()(int k, Sample& out) const { return read_column(*this, k, out); }
};

// What the two readers of a level in tiles whose side is a power of two share (a OneTileReader is
// made from the TileReader of its run): the line, the level's size, and on a non-periodic level the
// clamp to its edge (periodic levels, with power-of-two sides, wrap by masking, each reader its own
// way; the line reduced as for WrapReader). Non-periodic: clipped and padded as for ClampReader.
template <bool kBilinear, bool kPeriodic>
struct TiledLine {
  using Sample = std::conditional_t<kBilinear, Bilerp, Texel>;
  static constexpr bool kWraps = kPeriodic, kBilinearReads = kBilinear, kPadded = !kPeriodic;
  FixedLine line;
  std::int64_t w, h;  // level size
  void clamp_if_bounded(std::int64_t& i, std::int64_t& j) const {
    if constexpr (!kPeriodic) {
      i = clamp_index(i, w);
      j = clamp_index(j, h);
    }
  }
};

// A tiled level: a table lookup per texel. A tile the view did not pin (rounding at a level's
// depth boundary) is read through PinnedView::texel_at, which falls back to the coarsest level.
template <bool kBilinear, bool kPeriodic>
struct TileReader : TiledLine<kBilinear, kPeriodic> {
  using Sample = typename TiledLine<kBilinear, kPeriodic>::Sample;
  static constexpr bool kMayMiss = true;
  const PinnedView* terrain;
  int level;
  const Texel* const* tiles;  // LevelGrid::texel_tiles
  const int* stride;          // LevelGrid::texel_stride
  TileBox box;                // LevelGrid::box: the tables' slot of a tile
  int shift;                  // log2(tile size)
  const Texel* at(std::int64_t i, std::int64_t j) const {
    if constexpr (kPeriodic) {
      i &= this->w - 1;
      j &= this->h - 1;
    } else {
      this->clamp_if_bounded(i, j);
    }
    constexpr auto kSeam = kPeriodic ? TileBox::Seam::pow2 : TileBox::Seam::none;  // (periodic: power-of-two sides)
    const std::size_t t = box.slot<kSeam>(int(i >> shift), int(j >> shift));
    const std::int64_t mask = (std::int64_t(1) << shift) - 1;
    return tiles[t] ? tiles[t] + ((j & mask) * stride[t] + (i & mask)) : terrain->texel_at(level, i, j);
  }
  bool operator()(int k, Sample& out) const { return read_column(*this, k, out); }
};

// The tiles under a TileReader's sample k: the cells (tile column, tile row) of its first and of
// its last texel ((i, j) and, read bilinear, (i + 1, j + 1)), not yet reduced by the period, so
// that both change monotonically along the line; and a cell's slot in the level's tile tables.
struct TileCells {
  std::int64_t x0, y0, x1, y1;
  bool operator==(const TileCells&) const = default;
  bool one_tile() const { return x0 == x1 && y0 == y1; }
};
template <class Reader>
TileCells tile_cells(const Reader& r, int k) {
  std::int64_t i, j;
  float ax, ay;
  sample_cell(r, k, i, j, ax, ay);
  const std::int64_t last = Reader::kBilinearReads ? 1 : 0;
  std::int64_t i1 = i + last, j1 = j + last;
  r.clamp_if_bounded(i, j);
  r.clamp_if_bounded(i1, j1);
  return {i >> r.shift, j >> r.shift, i1 >> r.shift, j1 >> r.shift};
}
template <class Reader>
std::size_t tile_index(const Reader& r, const TileCells& c) {
  if constexpr (Reader::kWraps)  // (power-of-two sides: so are the counts of tiles)
    return r.box.template slot<TileBox::Seam::pow2>(int(c.x0 & (r.box.tiles_x - 1)), int(c.y0 & (r.box.tiles_y - 1)));
  return r.box.template slot<TileBox::Seam::none>(int(c.x0), int(c.y0));
}

// Samples [k0, k1) of a TileReader's line in runs under the same tiles: each(a, b, cells). A run's
// end is found by bisection (the cells are monotone along the line), so a line crossing a few
// tiles costs a few dozen cell computations, not one per column.
template <class Reader, class Each>
void tile_runs(const Reader& r, int k0, int k1, Each&& each) {
  for (int a = k0; a < k1;) {
    const TileCells cells = tile_cells(r, a);
    int lo = a + 1, hi = k1;  // the first sample under other tiles, or k1
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (tile_cells(r, mid) == cells)
        lo = mid + 1;
      else
        hi = mid;
    }
    each(a, lo, cells);
    a = lo;
  }
}

// Reads of a run of samples whose texels all lie in tile t of a tiled level (tile_runs): the
// TileReader's indices, clamping and wrap, read from that tile alone, where the TileReader loads
// the tile table's pointer and stride for every texel first.
template <bool kBilinear, bool kPeriodic>
struct OneTileReader : TiledLine<kBilinear, kPeriodic> {
  using Sample = typename TiledLine<kBilinear, kPeriodic>::Sample;
  static constexpr bool kMayMiss = false;
  const Texel* texels;  // the tile's packed texels
  std::int64_t stride;  // the tile's width
  std::int64_t mask;    // tile size - 1
  // (Periodic: the period is a multiple of the tile, so the mask wraps.)
  const Texel* at(std::int64_t i, std::int64_t j) const {
    this->clamp_if_bounded(i, j);
    return texels + ((j & mask) * stride + (i & mask));
  }
  bool operator()(int k, Sample& out) const { return read_column(*this, k, out); }
};
// The OneTileReader of a run in tile t (pinned) of `tiles`.
template <bool kBilinear, bool kPeriodic>
OneTileReader<kBilinear, kPeriodic> one_tile_reader(const TileReader<kBilinear, kPeriodic>& tiles, std::size_t t) {
  return {tiles, tiles.tiles[t], tiles.stride[t], (std::int64_t(1) << tiles.shift) - 1};
}

// A reader of samples shifted by `shift` columns (the non-periodic readers start at the first
// clipped column).
template <class Reader>
struct Shifted {
  using Sample = typename Reader::Sample;
  Reader reader;
  int shift;
  bool operator()(int k, Sample& t) const { return reader(k - shift, t); }
};

// Any level (tiled, any size, periodic or not): through PinnedView::texel_at, in double, clamped
// to +-2^52 samples before conversion.
template <bool kBilinear>
struct AnyReader {
  using Sample = std::conditional_t<kBilinear, Bilerp, Texel>;
  GroundLine line;
  const PinnedView* terrain;
  int level;
  bool operator()(int k, Sample& out) const {
    constexpr double kMax = 4503599627370496.0;  // 2^52
    const double x = std::clamp(line.x0 + k * line.dx, -kMax, kMax), y = std::clamp(line.y0 + k * line.dy, -kMax, kMax);
    const std::int64_t i = floor_to_int(x), j = floor_to_int(y);
    if constexpr (!kBilinear) {
      const Texel* t = terrain->texel_at(level, i, j);
      if (t) out = *t;
      return t;
    } else {
      const LevelGrid& g = terrain->grid(level);
      if (!terrain->periodic() && (i < -1 || j < -1 || i >= g.w || j >= g.h)) return false;
      const Texel *a = terrain->texel_clamped(level, i, j), *b = terrain->texel_clamped(level, i + 1, j);
      const Texel *c = terrain->texel_clamped(level, i, j + 1), *d = terrain->texel_clamped(level, i + 1, j + 1);
      if (!a || !b || !c || !d) return false;
      out = Bilerp(a, b, c, d, float(x - double(i)), float(y - double(j)));
      return true;
    }
  }
};

}  // namespace voxel
