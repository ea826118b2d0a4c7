// The Voxel Space sweep (after NovaLogic's Comanche and s-macke/VoxelSpace): for each depth from
// near to far, the ground line across the view, one height and colour read per column, one
// vertical span drawn from the projected height up to that column's y-buffer, the y-buffer raised.
// Steps grow with depth and coarser map levels are read further away. See docs/camera.md.
//
// Where the speed is (the loop itself is the classic one):
// - the depth schedule is made once per render (ground_line.hpp), the ground line and the
//   projection once per depth step, so a column costs a read, a multiply-add and a compare;
// - a read is one 8-byte texel (colour and height side by side, texel.hpp) through a reader chosen
//   per depth step for the level's layout (sampler.hpp): a mask on periodic power-of-two maps, a
//   clamp on other single-tile levels; on tiled levels the columns go in runs that stay in one
//   tile, each read from its tile alone (the tile table only where a read straddles two tiles);
// - spans go down a column-major 32-bit strip buffer (strip.hpp) in whole 16-row blocks, and the
//   strip is transposed into the image once; strips are as wide as the core's L2 allows (a depth
//   step's set-up is per strip);
// - reads in fixed point take the same loop eight columns at a time where the CPU has AVX2
//   (sweep_avx2.hpp): gathers keep eight reads in flight where a large dataset misses the caches,
//   a bilinear read and its colour blend are eight lanes' arithmetic, and the same bytes come out;
//   without blending the loop goes over a run twice, reading, projecting and raising the y-buffer
//   first and drawing the noted spans after, so that no branch on a read holds the reads after it;
// - a blended span needs the column's previous sample: each column keeps its edge, depth and
//   colour (columns.hpp), the colour made at the step that reads it (the wide loop makes eight at
//   once; made only on drawing, it would need the sample's four texels kept instead);
// - no per-column branch depends on the preset: sampling and span blending are template
//   parameters;
// - steps that cannot draw are not swept: before any terrain can be on screen (render.cpp,
//   drop_hidden_steps), and where the highest code under a step's ground line (the tiles' 16 x 16
//   block maxima) projects below every empty row of the strip (line_hidden; docs/performance.md
//   has the share of steps skipped).
#include <atomic>
#include <cmath>

#include "columns.hpp"
#include "sampler.hpp"
#include "strip.hpp"
#include "sweep_avx2.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/sweep_culling.hpp"

namespace voxel {

namespace {

// One depth step over columns [k0, k1) of a strip whose first sample column is s0: the classic
// inner loop. `read(k, texel)` is the sample under column k (false: no terrain there).
// (Reader and Projection by value: copies the compiler keeps in registers, since the span writes
// cannot alias them.)
template <bool kBlend, class Reader, class Writer>
[[gnu::noinline]] void sweep_line(const Reader read, const Projection p, double d, int k0, int k1, int s0,
                                  Columns& cols, Writer out) {
  int* const ybuf = cols.ybuf.data();
  double *const prev_edge = cols.prev_edge.data(), *const prev_d = cols.prev_d.data();
  Pixel* const prev_color = cols.prev_color.data();
  int open = cols.open;
#if VOXEL_SWEEP_AVX2
  if constexpr (Wide<Reader>::value)  // eight columns at a time where the CPU can
    if (use_avx2() && wide_ok(base_reader(read))) k0 = sweep_line_avx2<kBlend>(read, p, d, k0, k1, s0, cols, open, out);
#endif
  for (int k = k0; k < k1; ++k) {
    const int empty = ybuf[k];
    if (empty == 0) continue;  // column full
    typename Reader::Sample t;
    if (!read(k, t)) {  // read
      if constexpr (kBlend) prev_edge[k] = NAN;
      continue;
    }
    const double edge = p.edge(t.code);  // project
    const int top = top_row(edge, empty);
    if constexpr (kBlend) {
      const Pixel c = color_of(t);  // (every step: the next step may blend towards it)
      if (top < empty) blended_span(out, s0 + k, top, empty, prev_edge[k], prev_d[k], prev_color[k], edge, d, c);
      prev_edge[k] = edge;
      prev_d[k] = d;
      prev_color[k] = c;
    } else if (top < empty) {
      out.span(s0 + k, top, empty, color_of(t), d);  // draw the span [top, empty)
    }
    if (top < empty) {  // raise the y-buffer
      ybuf[k] = top;
      if (top == 0) --open;
    }
  }
  cols.open = open;
}

// Columns [k0, k1) of [0, n) where lo <= x0 + k dx < hi (a margin of rounding aside).
void clip(double x0, double dx, double lo, double hi, int n, int& k0, int& k1) {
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

// Whether no column of the strip can draw at this depth step: the highest code under the ground
// line (PinnedView::max_code, taken over pieces of the line no longer than a block) projects at
// or below the lowest empty row of every column. A sample draws only where its edge is at most
// lowest_empty - 1, so a half-row margin covers the loops' rounding (the AVX2 one in float).
template <bool kBilinear>
bool line_hidden(const PinnedView& terrain, int level, const GroundLine& g, int columns, const Projection& p,
                 int lowest_empty) {
  const double reach = lowest_empty - 0.5;
  const double per_column = std::max(std::abs(g.dx), std::abs(g.dy));
  const int piece = per_column > 0 ? int(std::clamp(kCodeBlock / per_column, 1.0, double(columns))) : columns;
  for (int k = 0; k < columns; k += piece) {
    const int last = std::min(columns - 1, k + piece - 1);
    const double xa = g.x0 + k * g.dx, xb = g.x0 + last * g.dx, ya = g.y0 + k * g.dy, yb = g.y0 + last * g.dy;
    // The samples the columns read (floor, and floor + 1 for bilinear), a sample of margin for
    // the fixed-point line's rounding.
    const float top =
        terrain.max_code(level, floor_to_int(std::min(xa, xb)) - 1, floor_to_int(std::max(xa, xb)) + 1 + kBilinear,
                         floor_to_int(std::min(ya, yb)) - 1, floor_to_int(std::max(ya, yb)) + 1 + kBilinear);
    if (!(p.edge(top) >= reach)) return false;  // may draw (also +inf: no bound)
  }
  return true;
}

// A depth step's reader for the level's layout, then the inner loop.
template <bool kBilinear, bool kBlend, class Writer>
void sweep_step(const RenderContext& cx, const GroundLine& g, int level, const Projection& p, double d, int s0,
                int columns, Columns& cols, Writer& out) {
  const PinnedView& terrain = *cx.terrain;
  const LevelGrid& grid = terrain.grid(level);
  DoubleLine line{g.x0, g.y0, g.dx, g.dy};
  const double span_x = std::abs(g.dx) * columns, span_y = std::abs(g.dy) * columns;
  constexpr double kRange = 1073741824.0;  // 2^30 samples: fixed point and int64 stay in range
  auto run = [&](auto&& line_for, int k0, int k1) {
    sweep_line<kBlend>(line_for(FixedLine(line)), p, d, k0, k1, s0, cols, out);
  };
  // A tiled level: the columns in runs under the same tiles (tile_runs), a run whose texels all
  // lie in one tile read from that tile alone (OneTileReader), others (a bilinear read across a
  // tile edge, a tile the view did not pin) through the TileReader. `wrap` maps a reader of
  // samples to one of columns (from_k0 below), `shift` the columns' offset.
  auto tile_by_tile = [&](auto&& tile_reader_for, auto&& wrap, int shift, int k0, int k1) {
    auto go = [&](auto l) {
      const auto tiles = tile_reader_for(l);
      using Tiles = decltype(tiles);
      tile_runs(tiles, k0 - shift, k1 - shift, [&](int a, int b, const TileCells& cells) {
        const std::size_t t = tile_index(tiles, cells);
        if (const Texel* texels = cells.one_tile() ? grid.texel_tiles[t] : nullptr)
          sweep_line<kBlend>(
              wrap(OneTileReader<kBilinear, decltype(l), Tiles::kWraps>{
                  l, texels, grid.texel_stride[t], (std::int64_t(1) << grid.tile_shift) - 1, grid.w, grid.h}),
              p, d, a + shift, b + shift, s0, cols, out);
        else
          sweep_line<kBlend>(wrap(tiles), p, d, a + shift, b + shift, s0, cols, out);
      });
    };
    go(FixedLine(line));
  };
  auto as_is = [](auto reader) { return reader; };
  const bool tiled = !grid.texels && grid.tile_shift >= 0;
  if (terrain.periodic() && grid.wmask >= 0 && (grid.texels || tiled) && span_x < kRange && span_y < kRange) {
    // Start reduced into the map, then moved by whole periods so that the line is >= 0.
    auto reduce = [](double x0, double dx, double span, double w) {
      x0 -= w * std::floor(x0 / w);
      return x0 + w * std::ceil((dx < 0 ? span : 0) / w);
    };
    line.x0 = reduce(line.x0, line.dx, span_x, grid.w);
    line.y0 = reduce(line.y0, line.dy, span_y, grid.h);
    if (grid.texels)
      run(
          [&](auto l) {
            return WrapReader<kBilinear, decltype(l)>{l, grid.texels, grid.w_shift, grid.wmask, grid.hmask};
          },
          0, columns);
    else {
      auto tiles = [&](auto l) {
        return TileReader<kBilinear, decltype(l), true>{
            l,      &terrain, level, grid.texel_tiles.data(), grid.texel_stride.data(), grid.tiles_x, grid.tile_shift,
            grid.w, grid.h};
      };
      tile_by_tile(tiles, as_is, 0, 0, columns);
    }
  } else if (!terrain.periodic() && (grid.texels || tiled)) {
    int k0 = 0, k1 = columns;
    const double lo = kBilinear ? -1 : 0;
    clip(line.x0, line.dx, lo, grid.w, columns, k0, k1);
    clip(line.y0, line.dy, lo, grid.h, columns, k0, k1);
    if (k0 >= k1) return;
    // From the first clipped column, 2 samples to the right and down (the readers' offset).
    line = {line.x0 + k0 * line.dx + 2, line.y0 + k0 * line.dy + 2, line.dx, line.dy};
    const int shift = k0;
    auto from_k0 = [shift](auto reader) { return Shifted<decltype(reader)>{reader, shift}; };
    if (grid.texels)
      run([&](auto l) { return from_k0(ClampReader<kBilinear, decltype(l)>{l, grid.texels, grid.w, grid.h}); }, k0, k1);
    else {
      auto tiles = [&](auto l) {
        return TileReader<kBilinear, decltype(l), false>{
            l,      &terrain, level, grid.texel_tiles.data(), grid.texel_stride.data(), grid.tiles_x, grid.tile_shift,
            grid.w, grid.h};
      };
      tile_by_tile(tiles, from_k0, shift, k0, k1);
    }
  } else {
    sweep_line<kBlend>(AnyReader<kBilinear>{line, &terrain, level}, p, d, 0, columns, s0, cols, out);
  }
}

template <bool kBilinear, bool kBlend, class Writer>
SweepSteps sweep(const RenderContext& cx, int s0, int s1, Writer& out) {
  const PinnedView& terrain = *cx.terrain;
  const Camera& cam = *cx.camera;
  const View& view = *cx.view;
  const int n = cx.n;
  const int rows = cam.height * n;
  const double F = view.focal * n;     // focal length in sample units
  const double yh = view.horizon * n;  // horizon row in sample rows
  const int columns = s1 - s0;
  // Sample column s looks along f + u r with u = (s + 0.5 - W n / 2) / F.
  const double u0 = (s0 + 0.5 - 0.5 * cam.width * n) / F;
  const double z0 = terrain.z_of(0), zs = terrain.z_of(1) - z0;

  Columns cols(columns, rows, kBlend);
  std::uint64_t steps = 0, culled = 0;
  const bool cull = zs > 0 && sweep_culling();  // (a higher code is a higher point)
  const DepthStep* held = nullptr;              // the last step skipped
  auto line_at = [&](const DepthStep& s) {
    return ground_line(view, cx.cam_x, cx.cam_y, s.d, u0, F, terrain.grid(s.level).inv_cell, kBilinear ? 0.5 : 0.0);
  };
  // Curvature: the ground drops by kappa s^2 at horizontal distance s; here s = d (the centre
  // column's), i.e. the camera rises by kappa d^2 (docs/camera.md states the error off-centre).
  auto projection_at = [&](double d) { return Projection(yh, F, cam.z + cx.curvature * d * d, z0, zs, d); };

  for (const DepthStep& step : cx.depths) {
    if (cols.open == 0) break;
    ++steps;
    const double d = step.d;
    if ((steps & 15) == 0) {  // stop when no empty row can be reached any more
      const int lowest_empty = voxel::lowest_empty(cols);
      // Terrain below the camera rises towards the horizon with depth: bound it by the horizon.
      const Projection highest(yh, F, cam.z, std::max(terrain.z_max(), cam.z), 0, d);
      if (top_row(highest.a, rows) >= lowest_empty) break;
    }
    const GroundLine line = line_at(step);
    const Projection projection = projection_at(step.d_project);
    // A step that cannot draw is skipped.
    if (cull && line_hidden<kBilinear>(terrain, step.level, line, columns, projection, lowest_empty(cols))) {
      ++culled;
      held = &step;
      continue;
    }
    // A blended span starts from its column's previous sample: the last step skipped leaves it
    // (run now, it draws nothing, as its skip showed; what the ones before it left, it overwrites,
    // but in columns that have left a bounded map, which draw nothing again).
    if (kBlend && held) {
      sweep_step<kBilinear, kBlend>(cx, line_at(*held), held->level, projection_at(held->d_project), held->d,
                                            s0, columns, cols, out);
      --culled;
    }
    held = nullptr;
    sweep_step<kBilinear, kBlend>(cx, line, step.level, projection, d, s0, columns, cols, out);
  }
  // The sky: the rows above every column's y-buffer once for the strip, the rest column by column.
  const int shared = out.sky_above(*std::min_element(cols.ybuf.begin(), cols.ybuf.end()));
  for (int k = 0; k < columns; ++k) out.sky_rows(s0 + k, shared, cols.ybuf[k]);
  return {steps, culled};
}

template <class Writer>
SweepSteps dispatch(const RenderContext& cx, int s0, int s1, Writer& out) {
  const bool bilinear = cx.quality->sampling == Sampling::bilinear;
  const bool blend = cx.quality->span_interpolation;
  if (bilinear) return blend ? sweep<true, true>(cx, s0, s1, out) : sweep<true, false>(cx, s0, s1, out);
  return blend ? sweep<false, true>(cx, s0, s1, out) : sweep<false, false>(cx, s0, s1, out);
}

std::atomic<bool> g_sweep_simd{true};
std::atomic<bool> g_sweep_culling{true};

}  // namespace

void set_sweep_culling(bool allowed) { g_sweep_culling.store(allowed); }
bool sweep_culling() { return g_sweep_culling.load(std::memory_order_relaxed); }

void set_sweep_simd(bool allowed) { g_sweep_simd.store(allowed); }
bool sweep_simd() { return g_sweep_simd.load(std::memory_order_relaxed); }

std::vector<DepthStep> depth_schedule(const Quality& q, const PinnedView& terrain, double near, double far) {
  std::vector<DepthStep> steps;
  double increment = q.step_min;
  for (double d = near; d <= far;) {
    increment += q.step_increment;
    const double step = std::max(increment, q.step_growth * d);  // to the next depth
    steps.push_back({d, terrain.level_for_depth(d), d + q.span_shift * step});
    d += step;
    if (steps.size() > (std::size_t(1) << 24))
      throw Error("quality.step_growth",
                  "the depth steps (step_min, step_growth) take more than 2^24 steps to the draw distance");
  }
  return steps;
}

void drop_hidden_steps(std::vector<DepthStep>& steps, double hidden) {
  std::size_t k = 0;  // steps[k + 1] hidden too: steps[k] is neither drawn nor blended from
  while (k + 1 < steps.size() && steps[k + 1].d_project <= hidden) ++k;
  steps.erase(steps.begin(), steps.begin() + std::ptrdiff_t(k));
}

SweepSteps sweep_strip(const RenderContext& cx, int s0, int s1, StripWriter& out) { return dispatch(cx, s0, s1, out); }

}  // namespace voxel
