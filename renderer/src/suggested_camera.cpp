// The default camera (see suggested_camera.hpp).
#include "voxel/render/suggested_camera.hpp"

#include <algorithm>
#include <cmath>

#include "voxel/render/render.hpp"

namespace voxel {

namespace {
constexpr double kHeadingDeg = 45;      // north-east: forward (1, -1) / sqrt 2, right (1, 1) / sqrt 2
constexpr double kCornerInset = 0.005;  // of each side: the camera stands over the map, not its edge
}  // namespace

double suggested_fill_bound(const TerrainInfo& info, const Camera& c) {
  const View v(c);
  const double ground = info.min_m / info.cell_size_m;  // cells
  if (c.z <= ground) return 0;
  // Earth curvature (on by default for georeferenced datasets) lowers far ground by
  // d^2 (1 - K) / 2R: counted, with the default K and the mean radius, so the bound holds with it.
  const Scene scene;
  const double drop_per_cell2 = info.cell_size_m * (1 - scene.refraction) / (2 * scene.earth_radius_m);
  const double s = std::sqrt(0.5);
  long long filled = 0;
  for (int col = 0; col < c.width; ++col) {
    const double u = v.u_at(col + 0.5, c.width);
    // A point at depth z along forward: C + z (f + u r); where it leaves the map (east or north).
    const double dx = s * (1 + u), dy = s * (u - 1);
    double z_far = c.distance;
    if (dx > 0) z_far = std::min(z_far, (info.width - c.x) / dx);
    if (dy < 0) z_far = std::min(z_far, c.y / -dy);
    if (dx < 0) z_far = std::min(z_far, c.x / -dx);
    // The far edge's row: rows below it (to the bottom) show the ground inside the map.
    const double above = c.z - ground + drop_per_cell2 * z_far * z_far;
    const double row = v.horizon + v.focal * above / z_far;
    filled += std::clamp(std::lround(double(c.height) - std::ceil(row)), 0L, long(c.height));
  }
  return double(filled) / (double(c.width) * c.height);
}

SuggestedCamera suggested_camera(const TerrainInfo& info, const Camera& view) {
  const double w = std::max(1, info.width), h = std::max(1, info.height);
  Camera c = view;
  c.x = w * kCornerInset;
  c.y = h * (1 - kCornerInset);
  c.heading_deg = kHeadingDeg;
  c.distance = std::clamp((w + h) * std::sqrt(0.5), 100.0, 1e6);
  const double top = info.max_m / info.cell_size_m;
  // Clear of the highest point by a twentieth of the map (a summit at the corner stays below).
  const double lowest = top + 0.05 * std::min(w, h);
  SuggestedCamera best;
  // The gentlest pitch whose view fills enough; at each pitch the highest altitude that does
  // (the most overview), found by bisection: the fill falls as the camera rises.
  for (double pitch = -15; pitch >= -60; pitch -= 5) {
    c.pitch_deg = pitch;
    c.z = lowest;
    if (suggested_fill_bound(info, c) < kSuggestedFill) continue;
    double lo = lowest, hi = lowest + 2 * std::max(w, h);
    for (int i = 0; i < 40; ++i) {
      c.z = 0.5 * (lo + hi);
      (suggested_fill_bound(info, c) >= kSuggestedFill ? lo : hi) = c.z;
    }
    c.z = lo;
    break;
  }
  if (suggested_fill_bound(info, c) < kSuggestedFill) {  // a map too flat and thin to fill: look down
    c.pitch_deg = -60;
    c.z = lowest;
  }
  best.x = c.x;
  best.y = c.y;
  best.alt_m = c.z * info.cell_size_m;
  best.heading_deg = c.heading_deg;
  best.pitch_deg = c.pitch_deg;
  best.distance = c.distance;
  return best;
}

}  // namespace voxel
