#pragma once
// The edge of a non-periodic map as the sweep and the reference both see it (docs/camera.md,
// "The map's own edge"): seen from outside, the map is a solid block whose side walls go down to
// the dataset's base (PinnedView::z_base) and below which there is no terrain. A column whose
// ground line enters the map at depth d_in > d_near shows no terrain in the rows whose ray is
// below the base at d_in; a camera over the map (d_in = d_near) is not affected.
#include <algorithm>
#include <cmath>

namespace voxel {

// The depths [lo, hi] of [d0, d1] where the ground line (x, y) + d (vx, vy) is over the map
// [0, w) x [0, h); lo > hi when it never is.
struct DepthRange {
  double lo, hi;
  // The ground line enters the map from outside, beyond the near plane d_near: the map's edge is
  // in view and rows below the base at `lo` show no terrain.
  bool enters_from_outside(double d_near) const { return lo > d_near && lo <= hi; }
};
inline DepthRange over_map(double x, double y, double vx, double vy, double w, double h, double d0, double d1) {
  DepthRange r{d0, d1};
  auto slab = [&r](double p, double v, double size) {
    if (std::abs(v) < 1e-300) {
      if (p < 0 || p >= size) r.hi = -1;
      return;
    }
    const double t1 = (0 - p) / v, t2 = (size * (1 - 1e-15) - p) / v;
    r.lo = std::max(r.lo, std::min(t1, t2));
    r.hi = std::min(r.hi, std::max(t1, t2));
  };
  slab(x, vx, w);
  slab(y, vy, h);
  return r;
}

// With water shown, the sea goes on outside a bounded map (docs/camera.md, "The map's own edge"):
// a plane at z_sea off [0, w) x [0, h). The ray z(d) = z0 + slope d + drop d^2 (drop >= 0: the
// curvature's fall of the ground, relative to the camera) meets it at the smallest d in
// [near, far] where z(d) <= z_sea and its ground point is off the map, i.e. outside `over` (the
// ground line's range over the map); NaN when it does not. A ray that met no terrain over the map
// shows the sea there. Lower rays meet it sooner: the rows of a column that show it are contiguous
// down to the next row that shows terrain (or the image's bottom).
inline double sea_beyond_edge(double z0, double slope, double drop, double z_sea, double near, double far,
                              DepthRange over) {
  const double c = z0 - z_sea;         // z(d) - z_sea = drop d^2 + slope d + c
  double a = -INFINITY, b = INFINITY;  // z(d) <= z_sea on [a, b]
  if (drop > 0) {
    const double disc = slope * slope - 4 * drop * c;
    if (!(disc >= 0)) return NAN;
    const double q = -0.5 * (slope + std::copysign(std::sqrt(disc), slope));  // the stable roots
    if (q == 0) return NAN;                                                   // slope = c = 0: a tangency
    a = std::min(q / drop, c / q);
    b = std::max(q / drop, c / q);
  } else if (slope < 0) {
    a = c / -slope;
  } else if (slope > 0) {
    if (c > 0) return NAN;
    b = -c / slope;
  } else if (c > 0) {
    return NAN;
  }
  a = std::max(a, near);
  b = std::min(b, far);
  if (!(a <= b)) return NAN;
  if (!(over.lo <= over.hi) || a < over.lo) return a;  // off the map before it (or never over it)
  if (over.hi < b) return std::max(a, over.hi);        // beyond it
  return NAN;
}

}  // namespace voxel
