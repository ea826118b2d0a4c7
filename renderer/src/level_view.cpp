#include "level_view.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <set>

#include "voxel/core/error.hpp"
#include "water.hpp"

namespace voxel {

namespace {

using Point = std::array<double, 2>;

// Clips a convex polygon to lo <= p[axis] <= hi (Sutherland-Hodgman, one slab).
std::vector<Point> clip_slab(const std::vector<Point>& poly, int axis, double lo, double hi) {
  auto clip = [&](const std::vector<Point>& in, double bound, bool keep_greater) {
    std::vector<Point> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Point& a = in[i];
      const Point& b = in[(i + 1) % in.size()];
      bool ain = keep_greater ? a[axis] >= bound : a[axis] <= bound;
      bool bin = keep_greater ? b[axis] >= bound : b[axis] <= bound;
      if (ain) out.push_back(a);
      if (ain != bin) {
        double t = (bound - a[axis]) / (b[axis] - a[axis]);
        out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
      }
    }
    return out;
  };
  if (poly.empty()) return poly;
  auto p = clip(poly, lo, true);
  if (p.empty()) return p;
  return clip(p, hi, false);
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The shortest run of indices mod n holding every value of `v` (indices in [0, n); sorted here):
// on a periodic map it starts after the widest gap between neighbours, the one across the seam
// included; else from the first to the last. A TileBox's x0, w (or y0, h).
void cover(std::vector<int>& v, int n, bool periodic, int& start, int& length) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  start = 0, length = 0;
  if (v.empty()) return;
  start = v.front();
  int gap = n - (v.back() - v.front() + 1);  // across the seam
  for (std::size_t i = 0; periodic && i + 1 < v.size(); ++i)
    if (v[i + 1] - v[i] - 1 > gap) gap = v[i + 1] - v[i] - 1, start = v[i + 1];
  length = n - gap;
}

}  // namespace

PinnedView::PinnedView(const Terrain& terrain, const Camera& camera, const View& view, const Quality& quality,
                       double exaggeration, int samples_per_side, TileLoading loading)
    : terrain_(&terrain), info_(&terrain.info()), loading_(loading) {
  const TerrainInfo& info = *info_;
  z_scale_ = info.scale * exaggeration / info.cell_size_m;
  z_offset_ = info.offset * exaggeration / info.cell_size_m;
  z_max_ = info.max_m * exaggeration / info.cell_size_m;
  z_min_ = info.min_m * exaggeration / info.cell_size_m;
  set_water(std::nullopt, {});
  const double focal = view.focal * samples_per_side;
  inv_focal_ = 1.0 / focal;
  lod_bias_ = quality.lod_bias;
  grids_.resize(info.levels);
  for (int k = 0; k < info.levels; ++k) {
    LevelGrid& g = grids_[k];
    g.level = k;
    g.w = info.level_width(k);
    g.h = info.level_height(k);
    g.tile_size = info.tile_size;
    g.tiles_x = info.tiles_x(k);
    g.tiles_y = info.tiles_y(k);
    g.box.tiles_x = g.tiles_x;
    g.box.tiles_y = g.tiles_y;
    g.tile_shift = (info.tile_size & (info.tile_size - 1)) == 0 ? int(std::log2(info.tile_size)) : -1;
    g.inv_cell = std::ldexp(1.0, -k);
    auto pow2 = [](int v) { return v > 0 && (v & (v - 1)) == 0; };
    if (pow2(g.w) && pow2(g.h)) {
      g.wmask = g.w - 1;
      g.hmask = g.h - 1;
    }
  }
  // Each level over the depths that read it; the coarsest is also the fallback, so pin it whole
  // when small.
  const double near = std::min(camera.near, camera.distance), far = camera.distance;
  for (int k = 0; k < info.levels; ++k) {
    double d0 = near, d1 = far;
    if (lod_bias_ >= -1e6) {
      // (a tolerance reads a level up to kStepLevels nearer than its depths: level_for_step)
      const int up = quality.tolerance ? kStepLevels : 0;
      if (k > 0) d0 = std::max(near, focal * std::exp2(k - up - lod_bias_));
      if (k + 1 < info.levels) d1 = std::min(far, focal * std::exp2(k + 1 - lod_bias_));
    } else if (k > 0) {
      continue;
    }
    if (d0 <= d1) want_level(k, d0 * 0.999, d1 * 1.001 + 1, camera, view);
  }
  // The coarsest level is the sweep's fallback at level boundaries; level-0-only views
  // (reference, height probes) never read it, so they do not load it.
  const int last = info.levels - 1;
  if (lod_bias_ >= -1e6 && std::int64_t(grids_[last].tiles_x) * grids_[last].tiles_y <= 16) want_all(last);
  std::sort(wanted_.begin(), wanted_.end());
  wanted_.erase(std::unique(wanted_.begin(), wanted_.end()), wanted_.end());
  size_tables();
}

void PinnedView::size_tables() {
  std::vector<int> xs, ys;
  for (std::size_t a = 0; a < wanted_.size();) {  // wanted_ is sorted by level, then row
    std::size_t b = a;
    xs.clear(), ys.clear();
    for (; b < wanted_.size() && wanted_[b].level == wanted_[a].level; ++b) {
      xs.push_back(wanted_[b].tx);
      if (ys.empty() || ys.back() != wanted_[b].ty) ys.push_back(wanted_[b].ty);
    }
    TileBox& box = grids_[wanted_[a].level].box;
    cover(xs, box.tiles_x, info_->periodic, box.x0, box.w);
    cover(ys, box.tiles_y, info_->periodic, box.y0, box.h);
    a = b;
  }
  for (auto& g : grids_) g.tiles.assign(g.box.slots(), nullptr);
}

std::size_t PinnedView::table_slots() const {
  std::size_t n = 0;
  for (const auto& g : grids_) n += g.tiles.size();
  return n;
}

void PinnedView::want_all(int k) {
  const LevelGrid& g = grids_[k];
  for (int ty = 0; ty < g.tiles_y; ++ty)
    for (int tx = 0; tx < g.tiles_x; ++tx) wanted_.push_back({k, ty, tx});
}

// Tile by tile independent work (a store read, a PNG decode, a packing; the terrain's
// calls are thread-safe and load outside their caches' locks).
void PinnedView::load_wanted(const std::function<void(int)>& load) const {
  const int n = int(wanted_.size());
  parallel_for(n, n > 1 ? loading_.threads : 1, load, loading_.priority);
}

void PinnedView::pin_tiles() {
  if (tiles_pinned_) return;
  tiles_pinned_ = true;
  pinned_.resize(wanted_.size());
  load_wanted([&](int i) { pinned_[i] = terrain_->tile(wanted_[i].level, wanted_[i].tx, wanted_[i].ty); });
  for (std::size_t i = 0; i < wanted_.size(); ++i) {
    LevelGrid& g = grids_[wanted_[i].level];
    g.tiles[g.box.slot(wanted_[i].tx, wanted_[i].ty)] = pinned_[i].get();
  }
  for (auto& g : grids_)
    if (g.one_tile()) g.single = g.tiles[g.box.slot(0, 0)];
}

void PinnedView::want_level(int k, double d0, double d1, const Camera& camera, const View& view) {
  LevelGrid& g = grids_[k];
  const double u0 = view.u_at(0, camera.width), u1 = view.u_at(camera.width, camera.width);
  auto at = [&](double d, double u) -> Point {
    return {(camera.x + d * (view.fx + u * view.rx)) * g.inv_cell,
            (camera.y + d * (view.fy + u * view.ry)) * g.inv_cell};
  };
  std::vector<Point> poly = {at(d0, u0), at(d0, u1), at(d1, u1), at(d1, u0)};
  // The camera's own cell too (near rows look straight down).
  poly.insert(poly.begin(), {camera.x * g.inv_cell, camera.y * g.inv_cell});
  const double margin = 2.0;
  double ymin = 1e300, ymax = -1e300;
  for (auto& p : poly) ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  ymin -= margin;
  ymax += margin;
  const std::int64_t ts = g.tile_size;
  std::set<std::pair<int, int>> tiles;  // (tx, ty)

  auto mark_columns = [&](int ty, double xlo, double xhi) {
    if (!info_->periodic) {
      std::int64_t a = std::max<std::int64_t>(0, std::int64_t(std::floor(xlo)));
      std::int64_t b = std::min<std::int64_t>(g.w - 1, std::int64_t(std::floor(xhi)));
      for (std::int64_t tx = a / ts; a <= b && tx <= b / ts; ++tx) tiles.insert({int(tx), ty});
      return;
    }
    if (xhi - xlo >= g.w) {
      for (int tx = 0; tx < g.tiles_x; ++tx) tiles.insert({tx, ty});
      return;
    }
    // Unwrapped sample range -> wrapped tiles, period by period.
    std::int64_t a = std::int64_t(std::floor(xlo)), b = std::int64_t(std::floor(xhi));
    for (std::int64_t q = floor_div(a, g.w); q <= floor_div(b, g.w); ++q) {
      std::int64_t lo = std::max(a - q * g.w, std::int64_t(0)), hi = std::min(b - q * g.w, std::int64_t(g.w - 1));
      for (std::int64_t tx = lo / ts; lo <= hi && tx <= hi / ts; ++tx) tiles.insert({int(tx), ty});
    }
  };

  auto band = [&](int ty, double y_lo, double y_hi) {
    auto part = clip_slab(poly, 1, y_lo - margin, y_hi + margin);
    if (part.empty()) return;
    double xlo = 1e300, xhi = -1e300;
    for (auto& p : part) xlo = std::min(xlo, p[0]), xhi = std::max(xhi, p[0]);
    mark_columns(ty, xlo - margin, xhi + margin);
  };

  if (!info_->periodic) {
    double a = std::max(ymin, 0.0), b = std::min(ymax, double(g.h) - 1e-9);
    if (a > b) return;
    for (std::int64_t ty = std::int64_t(a) / ts; ty <= std::int64_t(b) / ts; ++ty)
      band(int(ty), double(ty * ts), double(std::min<std::int64_t>((ty + 1) * ts, g.h)));
  } else if (ymax - ymin >= g.h + 2 * ts) {
    // Over a whole period in y: every tile row, each with the polygon's full x range.
    double xlo = 1e300, xhi = -1e300;
    for (auto& p : poly) xlo = std::min(xlo, p[0]), xhi = std::max(xhi, p[0]);
    for (int ty = 0; ty < g.tiles_y; ++ty) mark_columns(ty, xlo - margin, xhi + margin);
  } else {
    std::int64_t ya = std::int64_t(std::floor(ymin)), yb = std::int64_t(std::floor(ymax));
    for (std::int64_t q = floor_div(ya, g.h); q <= floor_div(yb, g.h); ++q)
      for (int ty = 0; ty < g.tiles_y; ++ty) {
        double lo = double(q * g.h + std::int64_t(ty) * ts);
        double hi = double(q * g.h + std::min<std::int64_t>((std::int64_t(ty) + 1) * ts, g.h));
        if (hi < ymin || lo > ymax) continue;
        band(ty, lo, hi);
      }
  }
  for (auto [tx, ty] : tiles) wanted_.push_back({k, ty, tx});
}

void PinnedView::set_water(std::optional<double> sea_level_m, Rgb water) {
  map_ = voxel::texel_map(*info_, sea_level_m, water);
  if (map_.has_sea || map_.nodata_sea) z_max_ = std::max(z_max_, z_offset_ + z_scale_ * map_.sea_code);
}

void PinnedView::pin_texels() {
  if (texels_pinned_) return;
  texels_pinned_ = true;
  packed_.resize(wanted_.size());
  load_wanted([&](int i) { packed_[i] = terrain_->texels(wanted_[i].level, wanted_[i].tx, wanted_[i].ty, map_); });
  for (auto& g : grids_) {
    g.texel_tiles.assign(g.tiles.size(), nullptr);
    g.texel_stride.assign(g.tiles.size(), 0);
    g.code_max.assign(g.tiles.size(), nullptr);
    g.code_min.assign(g.tiles.size(), nullptr);
    g.code_slope.assign(g.tiles.size(), nullptr);
  }
  for (std::size_t i = 0; i < wanted_.size(); ++i) {
    LevelGrid& g = grids_[wanted_[i].level];
    const std::size_t k = g.box.slot(wanted_[i].tx, wanted_[i].ty);
    g.texel_tiles[k] = packed_[i]->texel.get();
    g.texel_stride[k] = packed_[i]->w;
    // Both or neither: a block is known when its tile has its maxima and minima.
    const bool blocks =
        !packed_[i]->code_max.empty() && !packed_[i]->code_min.empty() && !packed_[i]->code_slope.empty();
    g.code_max[k] = blocks ? packed_[i]->code_max.data() : nullptr;
    g.code_min[k] = blocks ? packed_[i]->code_min.data() : nullptr;
    g.code_slope[k] = blocks ? packed_[i]->code_slope.data() : nullptr;
  }
  for (auto& g : grids_) {
    if (g.one_tile() && g.texel_tiles[g.box.slot(0, 0)]) {
      g.texels = g.texel_tiles[g.box.slot(0, 0)];
      if (g.wmask >= 0) g.w_shift = std::countr_zero(unsigned(g.w));
    }
    // Tile origins on the 16-sample grid, and on periodic maps a period of whole blocks, so that
    // a block-aligned index stays block-aligned wrapped.
    g.code_blocks = (g.one_tile() || g.tile_size % kCodeBlock == 0) &&
                    (!info_->periodic || (g.w % kCodeBlock == 0 && g.h % kCodeBlock == 0));
  }
}

template <class Visit>
bool PinnedView::for_each_block(int level, std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1,
                                Visit visit) const {
  const LevelGrid& g = grids_[level];
  if (!g.code_blocks) return false;
  if (!info_->periodic) {
    i0 = std::clamp<std::int64_t>(i0, 0, g.w - 1);
    i1 = std::clamp<std::int64_t>(i1, 0, g.w - 1);
    j0 = std::clamp<std::int64_t>(j0, 0, g.h - 1);
    j1 = std::clamp<std::int64_t>(j1, 0, g.h - 1);
  } else {  // a span of a whole period or more: the whole period, unwrapped
    if (i1 - i0 >= g.w) i0 = 0, i1 = g.w - 1;
    if (j1 - j0 >= g.h) j0 = 0, j1 = g.h - 1;
  }
  // An index's tile and place in it, wrapped on periodic maps (in the map already on others):
  // worked out once per row of blocks and once per run of blocks in a tile.
  const bool periodic = info_->periodic, one_tile = g.one_tile();
  auto tile_of = [&](std::int64_t v, std::int64_t n, std::int64_t mask, int& t, unsigned& l) {
    if (periodic) {
      if (mask >= 0) {
        v &= mask;
      } else {
        v %= n;
        if (v < 0) v += n;
      }
    }
    if (one_tile) {
      t = 0, l = unsigned(v);
    } else if (g.tile_shift >= 0) {
      t = int(v >> g.tile_shift), l = unsigned(v & (g.tile_size - 1));
    } else {
      t = int(v / g.tile_size), l = unsigned(v - std::int64_t(t) * g.tile_size);
    }
  };
  // Row by row of blocks, tile by tile along a row: the tile's slot once, then its blocks.
  // (code_blocks: a tile's blocks start at its origin, and on periodic maps its width is whole
  // blocks, so a run of blocks ends at the tile's right edge.)
  constexpr std::int64_t kAlign = ~std::int64_t(kCodeBlock - 1);
  constexpr unsigned kBlock = kCodeBlock;
  for (std::int64_t j = j0 & kAlign; j <= j1; j += kCodeBlock) {
    int ty;
    unsigned lj;
    tile_of(j, g.h, g.hmask, ty, lj);
    for (std::int64_t i = i0 & kAlign; i <= i1;) {
      int tx;
      unsigned li;
      tile_of(i, g.w, g.wmask, tx, li);
      const std::size_t k = periodic ? g.box.slot(tx, ty) : g.box.slot<TileBox::Seam::none>(tx, ty);
      if (!g.code_max[k]) return false;
      const unsigned bw = (unsigned(g.texel_stride[k]) + kBlock - 1) / kBlock;
      const unsigned n = std::min(unsigned(std::uint64_t(i1 - i) / kBlock) + 1, bw - li / kBlock);
      const std::size_t b0 = std::size_t(lj / kBlock) * bw + li / kBlock;
      for (unsigned b = 0; b < n; ++b) visit(k, b0 + b);
      i += std::int64_t(n) * kCodeBlock;
    }
  }
  return true;
}

float PinnedView::max_code(int level, std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1) const {
  const LevelGrid& g = grids_[level];
  float m = -INFINITY;
  const bool known =
      for_each_block(level, i0, i1, j0, j1, [&](std::size_t k, std::size_t b) { m = std::max(m, g.code_max[k][b]); });
  return known ? m : INFINITY;
}

PinnedView::CodeRange PinnedView::code_range(int level, std::int64_t i0, std::int64_t i1, std::int64_t j0,
                                             std::int64_t j1) const {
  const LevelGrid& g = grids_[level];
  CodeRange r{INFINITY, -INFINITY, 0};
  const bool known = for_each_block(level, i0, i1, j0, j1, [&](std::size_t k, std::size_t b) {
    r.lo = std::min(r.lo, g.code_min[k][b]);
    r.hi = std::max(r.hi, g.code_max[k][b]);
    r.slope = std::max(r.slope, g.code_slope[k][b]);
  });
  return known ? r : CodeRange{-INFINITY, INFINITY, INFINITY};
}

const Texel* PinnedView::texel_fallback(int level, std::int64_t i, std::int64_t j) const {
  const int last = int(grids_.size()) - 1;
  if (level == last) return nullptr;
  const int shift = last - level;
  return texel_at(last, i >> shift, j >> shift);
}

bool PinnedView::fetch_fallback(int level, std::int64_t i, std::int64_t j, std::uint16_t& code, Rgb& color) const {
  const int last = int(grids_.size()) - 1;
  if (level == last) return false;
  const int shift = last - level;
  return fetch(last, i >> shift, j >> shift, code, color);
}

bool PinnedView::exact(double x, double y, double& z, double rgb[3], bool* in_nodata) const {
  if (in_nodata) *in_nodata = false;
  if (!info_->periodic && (x < 0 || y < 0 || x >= info_->width || y >= info_->height)) return false;
  const double u = x - 0.5, v = y - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const std::int64_t i = std::int64_t(fu), j = std::int64_t(fv);
  const double ax = u - fu, ay = v - fv;
  std::uint16_t c[4];
  Rgb k[4];
  if (!fetch_clamped(0, i, j, c[0], k[0]) || !fetch_clamped(0, i + 1, j, c[1], k[1]) ||
      !fetch_clamped(0, i, j + 1, c[2], k[2]) || !fetch_clamped(0, i + 1, j + 1, c[3], k[3]))
    return false;
  auto water = [&](double depth_codes, bool known) {
    z = z_offset_ + z_scale_ * map_.sea_code;
    const double f = known ? water_shade(depth_codes * map_.metres_per_code) : 1.0;
    rgb[0] = map_.water.r * f, rgb[1] = map_.water.g * f, rgb[2] = map_.water.b * f;
    return true;
  };
  if (map_.nodata >= 0 && (c[0] == map_.nodata || c[1] == map_.nodata || c[2] == map_.nodata || c[3] == map_.nodata)) {
    if (in_nodata) *in_nodata = true;
    return map_.nodata_sea && water(0, false);
  }
  const double w[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  const double code = w[0] * c[0] + w[1] * c[1] + w[2] * c[2] + w[3] * c[3];
  if (map_.has_sea && code < map_.sea_code) return water(map_.sea_code - code, true);
  z = z_offset_ + z_scale_ * code;
  rgb[0] = w[0] * k[0].r + w[1] * k[1].r + w[2] * k[2].r + w[3] * k[3].r;
  rgb[1] = w[0] * k[0].g + w[1] * k[1].g + w[2] * k[2].g + w[3] * k[3].g;
  rgb[2] = w[0] * k[0].b + w[1] * k[1].b + w[2] * k[2].b + w[3] * k[3].b;
  return true;
}

// Largest code difference between horizontal and between vertical neighbours, per block of
// kSlopeBlock x kSlopeBlock level-0 samples (reading one sample past the block's right and bottom
// edges). The bilinear surface's gradient in a cell is at most sqrt(dx^2 + dy^2) of its corners.
void PinnedView::build_slope_blocks() {
  const LevelGrid& g = grids_[0];
  const int B = kSlopeBlock;
  blocks_x_ = (g.w + B - 1) / B;
  blocks_y_ = (g.h + B - 1) / B;
  // The blocks are kept for a box (as the tile tables', over blocks) around the pinned level-0
  // tiles' blocks and one block more each way: a block outside it has no pinned block among its
  // 3 x 3 neighbours, so they all share one bound, in the box's last slot.
  TileBox& box = slope_box_;
  box = TileBox{.tiles_x = blocks_x_, .tiles_y = blocks_y_};
  {
    std::vector<int> bxs, bys;
    auto blocks_of = [&](std::vector<int>& v, std::int64_t s0, std::int64_t s1, int n) {  // samples [s0, s1)
      for (std::int64_t b = s0 / B - 1; b <= (s1 - 1) / B + 1; ++b)
        if (info_->periodic)
          v.push_back(int((b % n + n) % n));
        else if (b >= 0 && b < n)
          v.push_back(int(b));
    };
    for (const Wanted& t : wanted_) {
      if (t.level != 0 || !g.tiles[g.box.slot(t.tx, t.ty)]) continue;
      const std::int64_t i0 = std::int64_t(t.tx) * g.tile_size, j0 = std::int64_t(t.ty) * g.tile_size;
      blocks_of(bxs, i0, std::min<std::int64_t>(i0 + g.tile_size, g.w), blocks_x_);
      blocks_of(bys, j0, std::min<std::int64_t>(j0 + g.tile_size, g.h), blocks_y_);
    }
    cover(bxs, blocks_x_, info_->periodic, box.x0, box.w);
    cover(bys, blocks_y_, info_->periodic, box.y0, box.h);
  }
  std::vector<float> own(box.slots(), -1.0f);
  // A sample's code as the surface has it: raised to the sea, nodata at the sea or absent (void).
  auto surface_code = [&](std::int64_t i, std::int64_t j, double& out) {
    std::uint16_t code;
    Rgb unused;
    if (!fetch_clamped(0, i, j, code, unused)) return false;
    if (map_.nodata >= 0 && code == map_.nodata) {
      if (!map_.nodata_sea) return false;
      out = map_.sea_code;
      return true;
    }
    out = map_.has_sea ? std::max<double>(code, map_.sea_code) : double(code);
    return true;
  };
  float pinned_max = 0;
  for (const Wanted& t : wanted_) {  // the pinned level-0 tiles
    if (t.level != 0 || !g.tiles[g.box.slot(t.tx, t.ty)]) continue;
    const std::int64_t i0 = std::int64_t(t.tx) * g.tile_size, j0 = std::int64_t(t.ty) * g.tile_size;
    const std::int64_t i1 = std::min<std::int64_t>(i0 + g.tile_size, g.w),
                       j1 = std::min<std::int64_t>(j0 + g.tile_size, g.h);
    for (std::int64_t j = j0; j < j1; ++j)
      for (std::int64_t i = i0; i < i1; ++i) {
        double c = 0, r = 0, b = 0;
        if (!surface_code(i, j, c)) continue;
        if (!surface_code(i + 1, j, r)) r = c;
        if (!surface_code(i, j + 1, b)) b = c;
        const double dx = std::abs(r - c), dy = std::abs(b - c);
        float& slot = own[box.slot(int(i / B), int(j / B))];
        float v = float(z_scale_ * std::sqrt(dx * dx + dy * dy));
        slot = std::max(slot, v);
        pinned_max = std::max(pinned_max, v);
      }
  }
  // Blocks the view never pinned read the coarsest level: bound them by the largest seen.
  for (auto& v : own)
    if (v < 0) v = pinned_max;
  block_slope_.assign(own.size(), 0.0f);
  for (int dy = 0; dy < box.h; ++dy)
    for (int dx = 0; dx < box.w; ++dx) {
      const int bx = (box.x0 + dx) % blocks_x_, by = (box.y0 + dy) % blocks_y_;
      float m = 0;
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          int nx = bx + ox, ny = by + oy;
          if (info_->periodic) {
            nx = (nx + blocks_x_) % blocks_x_;
            ny = (ny + blocks_y_) % blocks_y_;
          } else if (nx < 0 || ny < 0 || nx >= blocks_x_ || ny >= blocks_y_) {
            continue;
          }
          m = std::max(m, own[box.slot(nx, ny)]);
        }
      block_slope_[box.slot(bx, by)] = m * std::sqrt(2.0f) + 1e-6f;
    }
  block_slope_.back() = own.back() * std::sqrt(2.0f) + 1e-6f;  // outside: every neighbour unpinned
}

double PinnedView::lipschitz() const {
  return block_slope_.empty() ? 0.0 : *std::max_element(block_slope_.begin(), block_slope_.end());
}

double PinnedView::local_lipschitz(double x, double y) const {
  std::int64_t bx = std::int64_t(std::floor(x)) / kSlopeBlock, by = std::int64_t(std::floor(y)) / kSlopeBlock;
  if (info_->periodic) {
    bx = ((bx % blocks_x_) + blocks_x_) % blocks_x_;
    by = ((by % blocks_y_) + blocks_y_) % blocks_y_;
  } else {
    bx = std::clamp<std::int64_t>(bx, 0, blocks_x_ - 1);
    by = std::clamp<std::int64_t>(by, 0, blocks_y_ - 1);
  }
  return block_slope_[slope_box_.slot(int(bx), int(by))];
}

}  // namespace voxel
