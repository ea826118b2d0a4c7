// The Voxel Space sweep (after NovaLogic's Comanche and s-macke/VoxelSpace): for each depth from
// near to far, the ground line across the view, one height and colour read per column, one
// vertical span drawn from the projected height up to that column's y-buffer, the y-buffer raised.
// Steps grow with depth and coarser map levels are read further away. See docs/camera.md.
#include <cmath>

#include "strip.hpp"

namespace voxel {

namespace {

// What a column remembers of its previous depth sample, to blend a span between two samples.
struct PreviousSample {
  float z = 0, d = 0;
  Rgb color{};
  bool valid = false;
};


template <bool kBilinear, bool kSpanBlend, bool kFixed, class Writer>
std::uint64_t sweep(const RenderContext& cx, int s0, int s1, Writer& out) {
  const PinnedView& terrain = *cx.terrain;
  const Camera& cam = *cx.camera;
  const View& view = *cx.view;
  const Quality& q = *cx.quality;
  const int n = cx.n;
  const int rows = cam.height * n;
  const double F = view.focal * n;      // focal length in sample units
  const double yh = view.horizon * n;   // horizon row in sample rows
  const double zc = cam.z;
  const int columns = s1 - s0;
  // Sample column s looks along f + u r with u = (s + 0.5 - W n / 2) / F.
  const double u0 = (s0 + 0.5 - 0.5 * cam.width * n) / F;

  std::vector<int> ybuf(columns, rows);  // rows [0, ybuf) of the column are still empty
  std::vector<PreviousSample> prev(kSpanBlend ? columns : 0);
  int open = columns;
  std::uint64_t steps = 0;

  // Rows a terrain no higher than z_max can still reach at depths >= d: none above this row.
  auto highest_reachable_row = [&](double d) {
    const double zmax = terrain.z_max();
    const double row = zmax > zc ? yh - F * (zmax - zc) / d : yh;
    return int(std::ceil(row - 0.5));
  };

  const double near = std::min(cam.near, cam.distance), far = cam.distance;
  for (double d = near; d <= far && open > 0; d += std::max(q.step_min, q.step_growth * d)) {
    ++steps;
    if ((steps & 15) == 0) {  // stop when no empty row can be reached any more
      int lowest_empty = *std::max_element(ybuf.begin(), ybuf.end());
      if (lowest_empty <= highest_reachable_row(d)) break;
    }
    const int level = terrain.level_for_depth(d);
    // The ground line at depth d in this level's samples: its left end and the step between
    // neighbouring sample columns. Bilinear reads are centred on samples, hence the -0.5.
    const double scale = terrain.grid(level).inv_cell, shift = kBilinear ? 0.5 : 0.0;
    const double x0 = (cx.cam_x + d * (view.fx + u0 * view.rx)) * scale - shift;
    const double y0 = (cx.cam_y + d * (view.fy + u0 * view.ry)) * scale - shift;
    const double dx = d * view.rx / F * scale, dy = d * view.ry / F * scale;
    // Fixed point: 32.32 in an int64, stepped by addition (positions stay below 2^31 samples
    // because the camera is wrapped into the map and distances are limited to 1e7 cells).
    constexpr double kOne = 4294967296.0;
    std::int64_t fx = std::int64_t(x0 * kOne), fy = std::int64_t(y0 * kOne);
    const std::int64_t fdx = std::int64_t(dx * kOne), fdy = std::int64_t(dy * kOne);
    const double inv_d = 1.0 / d;
    for (int k = 0; k < columns; ++k, fx += fdx, fy += fdy) {
      const int top_empty = ybuf[k];
      if (top_empty == 0) continue;
      std::int64_t i, j;
      float ax, ay;
      if constexpr (kFixed) {
        i = fx >> 32;
        j = fy >> 32;
        ax = float(std::uint32_t(fx)) * float(1.0 / kOne);
        ay = float(std::uint32_t(fy)) * float(1.0 / kOne);
      } else {
        const double px = x0 + k * dx, py = y0 + k * dy;
        i = floor_to_int(px);
        j = floor_to_int(py);
        ax = float(px - double(i));
        ay = float(py - double(j));
      }
      Sample s;
      const bool hit = kBilinear ? terrain.bilinear_index(level, i, j, ax, ay, s) : terrain.nearest_index(level, i, j, s);
      if (!hit) {
        if constexpr (kSpanBlend) prev[k].valid = false;
        continue;
      }
      const double row = yh - F * (s.z - zc) * inv_d;  // projected height, in sample rows
      // First row whose centre is on or below the projected height: ceil(row - 0.5), clamped at 0.
      int top = row <= 0.5 ? 0 : row - 0.5 >= top_empty ? top_empty : int(-floor_to_int(0.5 - row));
      if (top < top_empty) {
        const int col = s0 + k;
        if constexpr (kSpanBlend) {
          // Blend along the span between the previous sample (projected at row_prev) and this
          // one (at row): t = 0 at row_prev, 1 at row, linear in screen rows. Within one depth
          // step d changes by under 1 %, so screen-linear is within 1 % of the perspective answer.
          const PreviousSample& p = prev[k];
          const double row_prev = p.valid ? yh - F * (p.z - zc) / p.d : row;
          if (p.valid && row_prev - row > 1e-9) {
            const double dt = -1.0 / (row_prev - row);
            const double t0 = (row_prev - (top + 0.5)) / (row_prev - row);
            out.gradient_span(col, top, top_empty, p.color, s.color, t0, dt, p.d + (d - p.d) * t0, (d - p.d) * dt);
          } else {
            out.span(col, top, top_empty, s.color, d);
          }
        } else {
          out.span(col, top, top_empty, s.color, d);
        }
        ybuf[k] = top;
        if (top == 0) --open;
      }
      if constexpr (kSpanBlend) prev[k] = {s.z, float(d), s.color, true};
    }
  }
  for (int k = 0; k < columns; ++k)
    for (int r = 0; r < ybuf[k]; ++r) out.sky(s0 + k, r);
  return steps;
}

template <class Writer>
std::uint64_t dispatch(const RenderContext& cx, int s0, int s1, Writer& out) {
  const bool bilinear = cx.quality->sampling == Sampling::bilinear;
  const bool blend = cx.quality->span_interpolation;
  if (cx.quality->fixed_point) {
    if (bilinear) return blend ? sweep<true, true, true>(cx, s0, s1, out) : sweep<true, false, true>(cx, s0, s1, out);
    return blend ? sweep<false, true, true>(cx, s0, s1, out) : sweep<false, false, true>(cx, s0, s1, out);
  }
  if (bilinear) return blend ? sweep<true, true, false>(cx, s0, s1, out) : sweep<true, false, false>(cx, s0, s1, out);
  return blend ? sweep<false, true, false>(cx, s0, s1, out) : sweep<false, false, false>(cx, s0, s1, out);
}

}  // namespace

std::uint64_t sweep_strip(const RenderContext& cx, int s0, int s1, DirectWriter& out) { return dispatch(cx, s0, s1, out); }
std::uint64_t sweep_strip(const RenderContext& cx, int s0, int s1, SupersampleWriter& out) {
  return dispatch(cx, s0, s1, out);
}

}  // namespace voxel
