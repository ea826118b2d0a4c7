// The exact image of the camera contract: for every sample, the smallest depth d in
// [d_near, d_far] where the bilinear surface reaches the sample's ray, found by a march that
// cannot step over a crossing and then refined by Illinois false position, all in double precision.
//
// Why the march is safe: along column u the ground point moves |f + u r| cells per unit of d and
// the surface's slope is at most L (PinnedView::lipschitz), so the gap between ray and surface,
// gap(d) = z_cam + s d - z(P(d)), falls at most at rate L |f + u r| - s. A step of gap / rate can
// therefore not pass a zero of gap; a floor of 1e-3 cells keeps the march moving at tangencies
// (a crossing shorter than that can be missed: the only approximation, far below a pixel).
// L is taken locally where possible (per 8 x 8 block, valid for a step that stays within one block
// of here) and globally otherwise, so flat valleys are crossed in long steps.
// Nodata (issue 10): a cell with a nodata corner is no surface (or flat sea), and the surface jumps
// at its edge, which no slope bound covers; there the march steps at most half a cell, and a step
// out of such a cell goes back to where the surface begins (bisection to the hole's edge), so a
// ray below the edge meets its face there (docs/camera.md: the far edge is a vertical face), and
// the slope bound holds from that edge on. It can miss only a valid cell's corner shorter than
// half a cell along the ray (far below a pixel).
#include <cmath>
#include <limits>

#include "cancel.hpp"
#include "map_edge.hpp"
#include "strip.hpp"

namespace voxel {

namespace {

template <class Writer>
StripSteps march(const RenderContext& cx, int s0, int s1, double lipschitz, Writer& out) {
  const PinnedView& terrain = *cx.terrain;
  const Camera& cam = *cx.camera;
  const View& view = *cx.view;
  const int n = cx.n;
  const int rows = cam.height * n;
  const double F = view.focal * n, yh = view.horizon * n, zc = cam.z;
  const double zmax = terrain.z_max(), base = terrain.z_base();
  const double W = terrain.info().width, H = terrain.info().height;
  // With water on a bounded map the sea goes on beyond its edge, at the base (the sea level).
  const bool sea_beyond = !terrain.periodic() && terrain.texel_map().has_sea;
  const Rgb water = terrain.texel_map().water;
  std::uint64_t steps = 0, terrain_columns = 0;

  for (int s = s0; s < s1; ++s) {
    throw_if_cancelled();  // a sample column costs ~1 ms here: stop within one when asked
    const double u = (s + 0.5 - 0.5 * cam.width * n) / F;
    const double vx = view.fx + u * view.rx, vy = view.fy + u * view.ry;
    const double speed = std::hypot(vx, vy);
    const double near = std::min(cam.near, cam.distance);
    double lo = near, hi = cam.distance;
    if (!terrain.periodic()) {  // march only where the ground line is over the map
      const DepthRange over = over_map(cx.cam_x, cx.cam_y, vx, vy, W, H, lo, hi);
      lo = over.lo;
      hi = over.hi;
    }
    int r = rows - 1;  // the lowest empty row: the next to be hit
    double z = 0, rgb[3];
    bool in_nodata = false;  // the last surface() was in a cell with a nodata corner
    auto surface = [&](double d) {
      ++steps;
      return terrain.exact(cx.cam_x + d * vx, cx.cam_y + d * vy, z, rgb, &in_nodata);
    };
    // Curvature exactly: the ground at horizontal distance s = d speed drops by kappa s^2, which
    // only raises the gap with d, so the march's rate bound below still holds.
    const double drop = cx.curvature * speed * speed;
    auto gap = [&](double d, double slope) {
      return surface(d) ? zc + slope * d + drop * d * d - z : std::numeric_limits<double>::infinity();
    };
    // Rows that meet no terrain: sky, or with water on a bounded map the sea beyond its edge
    // (map_edge.hpp), in the full water colour (its depth unknown) where the ray meets it.
    const DepthRange over{lo, hi};
    bool shows_sea = false;
    auto no_terrain = [&](int row) {
      const double at =
          sea_beyond ? sea_beyond_edge(zc, (yh - (row + 0.5)) / F, drop, base, near, cam.distance, over) : NAN;
      if (std::isnan(at))
        out.sky(s, row);
      else
        out.put(s, row, water, at);
      shows_sea = shows_sea || !std::isnan(at);
    };
    // Seen from outside, the map ends at its base: a ray below it where the column enters the
    // map shows no terrain (map_edge.hpp).
    if (over.enters_from_outside(near))
      for (; r >= 0 && zc + (yh - (r + 0.5)) / F * lo + drop * lo * lo < base; --r) no_terrain(r);
    const int r_floor = r;        // rows below it are below the map's base: no terrain
    double d = lo, bracket = lo;  // no row below r crosses before `bracket`
    bool first = true;
    bool from_nodata = false;  // the march stepped to d from a point in a nodata cell
    while (r >= 0 && lo <= hi) {
      const double slope = (yh - (r + 0.5)) / F;
      double g = gap(d, slope);
      if (from_nodata && !in_nodata && std::isfinite(g)) {
        // Out of a hole: the surface begins at its edge somewhere in (bracket, d]; march from there.
        double a = bracket, b = d;
        for (int i = 0; i < 60 && b - a > 1e-9 * (1 + b); ++i) {
          const double m = 0.5 * (a + b);
          (surface(m) && !in_nodata ? b : a) = m;
        }
        bracket = a, d = b;
        g = gap(d, slope);
        from_nodata = false;
      }
      if (g <= 0) {
        double hit = d;
        if (!first && d > bracket) {
          // Illinois false position on [bracket, d]: gap > 0 at a, <= 0 at b; converges in a few
          // steps where plain bisection would take ~40, and keeps the root bracketed.
          double a = bracket, b = d, ga = gap(a, slope), gb = g;
          int side = 0;
          for (int i = 0; i < 60 && b - a > 1e-9 * (1 + b); ++i) {
            double m = (ga > 0 && gb <= 0 && ga - gb > 0) ? b - gb * (b - a) / (gb - ga) : 0.5 * (a + b);
            if (!(m > a && m < b)) m = 0.5 * (a + b);
            double gm = gap(m, slope);
            if (gm <= 0) {
              b = m, gb = gm;
              if (side == -1) ga *= 0.5;
              side = -1;
            } else {
              a = m, ga = gm;
              if (side == 1) gb *= 0.5;
              side = 1;
            }
          }
          hit = b;
        }
        surface(hit);
        out.put(s, r, Rgb{std::uint8_t(rgb[0] + 0.5), std::uint8_t(rgb[1] + 0.5), std::uint8_t(rgb[2] + 0.5)}, hit);
        bracket = hit;
        --r;
        continue;
      }
      first = false;
      if (d >= hi) break;
      const double ray = zc + slope * d + drop * d * d;  // relative to the dropped ground
      if (slope >= 0 && ray > zmax) break;               // this ray and every higher one climb away from the terrain
      // Within one slope block of here the local bound holds; further, only the global one.
      const double local = terrain.local_lipschitz(cx.cam_x + d * vx, cx.cam_y + d * vy);
      const double reach = PinnedView::kSlopeBlock / speed;
      const double rate_local = local * speed - slope, rate = lipschitz * speed - slope;
      double step = rate > 0 ? g / rate : std::numeric_limits<double>::infinity();
      double step_local = rate_local > 0 ? g / rate_local : std::numeric_limits<double>::infinity();
      step = std::max(step, std::min(step_local, reach));
      if (in_nodata) step = std::min(step, 0.5 / speed);
      if (slope < 0 && ray > zmax) step = std::max(step, (zmax - ray) / slope);  // fly down to z_max
      step = std::max(step, 1e-3 + 1e-9 * d);
      from_nodata = in_nodata;  // the last surface() was at d (gap above)
      bracket = d;
      d = std::min(d + step, hi);
    }
    const bool hit = r < r_floor;  // a row was hit (r only falls past r_floor by a hit)
    for (; r >= 0; --r) no_terrain(r);
    terrain_columns += hit || shows_sea;
  }
  return {steps, 0, terrain_columns};
}

}  // namespace

StripSteps reference_strip(const RenderContext& cx, int s0, int s1, double lipschitz, StripWriter& out) {
  return march(cx, s0, s1, lipschitz, out);
}

bool reference_camera_below(const RenderContext& cx) {
  double z, rgb[3];
  return cx.terrain->exact(cx.cam_x, cx.cam_y, z, rgb) && cx.camera->z < z;
}

}  // namespace voxel
