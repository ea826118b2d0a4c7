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

}  // namespace voxel
