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

Rgb lerp(Rgb a, Rgb b, double t) {
  auto m = [&](std::uint8_t x, std::uint8_t y) { return std::uint8_t(x + (y - x) * t + 0.5); };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

template <bool kBilinear, bool kSpanBlend, class Writer>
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
    // The ground line at depth d: its left end and the step between neighbouring sample columns.
    const double x0 = cx.cam_x + d * (view.fx + u0 * view.rx), y0 = cx.cam_y + d * (view.fy + u0 * view.ry);
    const double dx = d * view.rx / F, dy = d * view.ry / F;
    const double inv_d = 1.0 / d;
    for (int k = 0; k < columns; ++k) {
      const int top_empty = ybuf[k];
      if (top_empty == 0) continue;
      Sample s;
      const double px = x0 + k * dx, py = y0 + k * dy;
      const bool hit = kBilinear ? terrain.bilinear(level, px, py, s) : terrain.nearest(level, px, py, s);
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
          const PreviousSample& p = prev[k];
          for (int r = top; r < top_empty; ++r) {
            // Where the ray through row r meets the straight segment between the two samples.
            double t = 1;
            if (p.valid) {
              const double slope = (yh - (r + 0.5)) / F;
              const double den = slope * (d - p.d) - (s.z - p.z);
              if (den != 0) t = std::clamp(((p.z - zc) - slope * p.d) / den, 0.0, 1.0);
            }
            out.put(col, r, lerp(p.color, s.color, t), p.d + (d - p.d) * t);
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
  if (bilinear) return blend ? sweep<true, true>(cx, s0, s1, out) : sweep<true, false>(cx, s0, s1, out);
  return blend ? sweep<false, true>(cx, s0, s1, out) : sweep<false, false>(cx, s0, s1, out);
}

}  // namespace

std::uint64_t sweep_strip(const RenderContext& cx, int s0, int s1, DirectWriter& out) { return dispatch(cx, s0, s1, out); }
std::uint64_t sweep_strip(const RenderContext& cx, int s0, int s1, SupersampleWriter& out) {
  return dispatch(cx, s0, s1, out);
}

}  // namespace voxel
