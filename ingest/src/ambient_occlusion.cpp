#include "ambient_occlusion.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace voxel::ingest_detail {

namespace {

struct Offset {
  int dx, dy;
  double fx, fy;    // the ray's exact point (the first t of this sample), for the edge test
  double inv_dist;  // 1 / distance in metres
};

}  // namespace

Raster<float> sky_view(const Raster<float>& z, int r0, int r1, double dx_m, double dy_m, const AoParams& p) {
  const int w = z.width, h = z.height;
  Raster<float> out(w, r1 - r0, std::numeric_limits<float>::quiet_NaN());
  // Per direction the distinct sample offsets along the ray, nearest first.
  std::vector<std::vector<Offset>> rays(p.directions);
  for (int k = 0; k < p.directions; ++k) {
    const double a = 2 * std::numbers::pi * k / p.directions;
    const double ux = std::sin(a), uy = -std::cos(a);  // azimuth clockwise from north (-y)
    for (int t = 1; t <= p.radius; ++t) {
      const int ox = int(std::lround(t * ux)), oy = int(std::lround(t * uy));
      if (!rays[k].empty() && rays[k].back().dx == ox && rays[k].back().dy == oy) continue;
      rays[k].push_back({ox, oy, t * ux, t * uy, 1.0 / std::hypot(ox * dx_m, oy * dy_m)});
    }
  }
  auto rows = [&](int ra, int rb) {
    for (int r = ra; r < rb; ++r)
      for (int c = 0; c < w; ++c) {
        const float z0f = z.at(c, r);
        if (std::isnan(z0f)) continue;
        const double z0 = z0f * p.z;
        double sum_sin = 0;
        for (const auto& ray : rays) {
          double best = 0;  // tan of the horizon angle, clamped at the horizontal
          for (const Offset& o : ray) {
            // The ray ends where its exact point leaves the outermost sample centres.
            if (r + o.fy < 0 || r + o.fy > h - 1) break;
            if (!p.periodic_x && (c + o.fx < 0 || c + o.fx > w - 1)) break;
            int cc = c + o.dx;
            const int rr = r + o.dy;
            if (p.periodic_x) cc = ((cc % w) + w) % w;
            const float zt = z.at(cc, rr);
            if (std::isnan(zt)) continue;
            best = std::max(best, (zt * p.z - z0) * o.inv_dist);
          }
          sum_sin += best / std::sqrt(1 + best * best);
        }
        out.at(c, r - r0) = float(1.0 - sum_sin / p.directions);
      }
  };
  parallel_rows(
      r1 - r0, [&](int a, int b) { rows(r0 + a, r0 + b); }, 8);  // rows are independent
  return out;
}

}  // namespace voxel::ingest_detail
