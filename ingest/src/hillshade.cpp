#include "hillshade.hpp"

#include "ingest_trace.hpp"
#include "parallel.hpp"
#include "voxel/core/angles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace voxel::ingest_detail {

namespace {

// The 3 x 3 window around (c, r) in gdaldem's order: 0 1 2 / 3 4 5 / 6 7 8 (row 0 is north).
// Outside the raster a periodic axis wraps; a non-periodic one continues the plane through the
// edge sample and its inner neighbour (v = 2 z_edge - z_inner).
void window(const Raster<float>& z, int c, int r, bool periodic_x, bool periodic_y, double win[9]) {
  const int w = z.width, h = z.height;
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      int cc = c + dc, rr = r + dr;
      if (periodic_x) cc = (cc + w) % w;
      if (periodic_y) rr = (rr + h) % h;
      const int ic = std::clamp(cc, 0, w - 1), ir = std::clamp(rr, 0, h - 1);
      double v = z.at(ic, ir);
      if (cc != ic || rr != ir)
        v = 2.0 * v - z.at(std::clamp(2 * ic - cc, 0, w - 1), std::clamp(2 * ir - rr, 0, h - 1));
      win[(dr + 1) * 3 + (dc + 1)] = v;
    }
  }
  // Nodata neighbours are never read as heights: like the raster edge, the plane through the
  // centre and the opposite neighbour continues (or, with that one missing too, the centre's
  // height: gdaldem -compute_edges' choice).
  for (int k = 0; k < 9; ++k)
    if (std::isnan(win[k])) win[k] = std::isnan(win[8 - k]) ? win[4] : 2.0 * win[4] - win[8 - k];
}

void gradient(const double* a, HillshadeAlgorithm alg, double inv_ewres, double inv_nsres, double& x, double& y) {
  if (alg == HillshadeAlgorithm::zevenbergen_thorne) {
    x = (a[3] - a[5]) * inv_ewres;
    y = (a[7] - a[1]) * inv_nsres;
  } else {
    x = ((a[0] + a[3] + a[3] + a[6]) - (a[2] + a[5] + a[5] + a[8])) * inv_ewres;
    y = ((a[6] + a[7] + a[7] + a[8]) - (a[0] + a[1] + a[1] + a[2])) * inv_nsres;
  }
}

// Horn or Zevenbergen-Thorne shade (not multidirectional) of the interior samples 1 .. w - 2 of a
// row from the rows above and below it, with the arithmetic of hillshade()'s general path in the
// same order (so the same floats) where the kernel reads no nodata, and NaN where it reads one.
// No branch or call per sample, so that the compiler vectorises the loop (hillshade.cpp is built
// with -fno-math-errno -fno-trapping-math for it: ingest/CMakeLists.txt).
struct RowShade {
  double inv_ewres, inv_nsres, sin_alt, cos_az, sin_az, square_z;
  template <HillshadeAlgorithm alg>
  void interior(const float* up, const float* mid, const float* down, int w, float* out) const {
    for (int c = 1; c + 1 < w; ++c) {
      double x, y;
      if constexpr (alg == HillshadeAlgorithm::zevenbergen_thorne) {
        x = (double(mid[c - 1]) - double(mid[c + 1])) * inv_ewres;
        y = (double(down[c]) - double(up[c])) * inv_nsres;
      } else {
        const double a0 = up[c - 1], a1 = up[c], a2 = up[c + 1], a3 = mid[c - 1], a5 = mid[c + 1];
        const double a6 = down[c - 1], a7 = down[c], a8 = down[c + 1];
        x = ((a0 + a3 + a3 + a6) - (a2 + a5 + a5 + a8)) * inv_ewres;
        y = ((a6 + a7 + a7 + a8) - (a0 + a1 + a1 + a2)) * inv_nsres;
      }
      const double cang = (sin_alt - (y * cos_az - x * sin_az)) / std::sqrt(1 + square_z * (x * x + y * y));
      out[c] = float(1.0 + 254.0 * std::max(cang, 0.0));  // cang <= 0 ? 1 : 1 + 254 cang, NaN kept
    }
  }
};

}  // namespace

Raster<float> hillshade(const Raster<float>& z, double dx_m, double dy_m, const ShadeParams& p) {
  Raster<float> out(z.width, z.height);
  if (p.algorithm == HillshadeAlgorithm::none) {  // unshaded: colour x 255 / 255
    for (std::size_t k = 0; k < z.v.size(); ++k) out.v[k] = std::isnan(z.v[k]) ? z.v[k] : 255.0f;
    return out;
  }
  // gdaldem: inv_ewres = 1 / gt[1], inv_nsres = 1 / gt[5] (negative on a north-up grid);
  // z_factor = z / 8 (Horn) or z / 2 (Zevenbergen-Thorne) turns the kernel sums into slopes.
  const double inv_ewres = 1.0 / dx_m, inv_nsres = -1.0 / dy_m;
  const double zf = p.z / (p.algorithm == HillshadeAlgorithm::zevenbergen_thorne ? 2.0 : 8.0);
  const double sin_alt = std::sin(radians(p.altitude)), cos_alt_z = std::cos(radians(p.altitude)) * zf;
  const double az = radians(p.azimuth);
  const double cos_az = std::cos(az) * cos_alt_z, sin_az = std::sin(az) * cos_alt_z;
  const double square_z = zf * zf;
  const double c225 = std::cos(radians(225)) * cos_alt_z;
  const HillshadeAlgorithm grad = p.algorithm == HillshadeAlgorithm::zevenbergen_thorne
                                      ? HillshadeAlgorithm::zevenbergen_thorne
                                      : HillshadeAlgorithm::horn;
  // The shade of one sample through window(): edges, wrap and nodata neighbours.
  auto shade_at = [&](int c, int r) {
    if (std::isnan(z.at(c, r))) return z.at(c, r);  // nodata has no shade
    double win[9];
    window(z, c, r, p.periodic_x, p.periodic_y, win);
    double x, y;
    gradient(win, grad, inv_ewres, inv_nsres, x, y);
    const double xx_plus_yy = x * x + y * y;
    double shade;
    if (p.algorithm != HillshadeAlgorithm::multidirectional) {
      const double cang = (sin_alt - (y * cos_az - x * sin_az)) / std::sqrt(1 + square_z * xx_plus_yy);
      shade = cang <= 0 ? 1.0 : 1.0 + 254.0 * cang;
    } else if (xx_plus_yy == 0.0) {
      shade = 1.0 + 254.0 * sin_alt;
    } else {
      // USGS multidirectional oblique weighting (Mark 1992), as gdaldem -multidirectional.
      const double v225 = std::max(0.0, sin_alt + (x - y) * c225);
      const double v270 = std::max(0.0, sin_alt - x * cos_alt_z);
      const double v315 = std::max(0.0, sin_alt + (x + y) * c225);
      const double v360 = std::max(0.0, sin_alt - y * cos_alt_z);
      const double w225 = 0.5 * xx_plus_yy - x * y, w270 = x * x, w315 = xx_plus_yy - w225, w360 = y * y;
      const double cang =
          (w225 * v225 + w270 * v270 + w315 * v315 + w360 * v360) / xx_plus_yy / std::sqrt(1 + square_z * xx_plus_yy);
      shade = 1.0 + 127.0 * cang;
    }
    return float(shade);
  };
  const int w = z.width, h = z.height;
  const bool fast = p.algorithm != HillshadeAlgorithm::multidirectional && w >= 3;
  const RowShade row_shade{inv_ewres, inv_nsres, sin_alt, cos_az, sin_az, square_z};
  parallel_rows(h, [&](int ra, int rb) {
    TraceSpan span("hillshade rows");
    for (int r = ra; r < rb; ++r) {
      float* o = &out.at(0, r);
      if (!fast || r == 0 || r + 1 == h) {
        for (int c = 0; c < w; ++c) o[c] = shade_at(c, r);
        continue;
      }
      const float* mid = &z.at(0, r);
      if (grad == HillshadeAlgorithm::horn)
        row_shade.interior<HillshadeAlgorithm::horn>(mid - w, mid, mid + w, w, o);
      else
        row_shade.interior<HillshadeAlgorithm::zevenbergen_thorne>(mid - w, mid, mid + w, w, o);
      o[0] = shade_at(0, r);
      o[w - 1] = shade_at(w - 1, r);
      // A nodata sample the kernel read made the shade NaN; a nodata centre it did not read.
      for (int c = 1; c + 1 < w; ++c)
        if (std::isnan(o[c]) || std::isnan(mid[c])) o[c] = shade_at(c, r);
    }
  });
  return out;
}

Raster<std::uint8_t> cast_shadows(const Raster<float>& z, double dx_m, double dy_m, const ShadeParams& p) {
  Raster<std::uint8_t> shadow(z.width, z.height, 0);
  const int w = z.width, h = z.height;
  const double az = radians(p.azimuth);
  const double sx = std::sin(az), sy = -std::cos(az);  // towards the sun, in cells (north is -y)
  const double step_m = std::hypot(sx * dx_m, sy * dy_m);
  const double rise = std::tan(radians(p.altitude)) * step_m;  // metres the sun line rises per step
  float zmax = -std::numeric_limits<float>::infinity();
  for (float v : z.v)
    if (v > zmax) zmax = v;  // NaN (nodata) never compares greater
  auto sample = [&](double x, double y, bool& inside) {
    // Bilinear between sample centres; cell (i, j) has its centre at (i + 0.5, j + 0.5).
    x -= 0.5;
    y -= 0.5;
    if ((!p.periodic_x && (x < 0 || x > w - 1)) || (!p.periodic_y && (y < 0 || y > h - 1))) {
      inside = false;
      return 0.0;
    }
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = x - fx, ty = y - fy;
    auto at = [&](long i, long j) {
      const long ii = p.periodic_x ? ((i % w) + w) % w : std::min<long>(i, w - 1);
      const long jj = p.periodic_y ? ((j % h) + h) % h : std::min<long>(j, h - 1);
      return double(z.at(int(ii), int(jj)));
    };
    const long i = long(fx), j = long(fy);
    inside = true;
    return (at(i, j) * (1 - tx) + at(i + 1, j) * tx) * (1 - ty) +
           (at(i, j + 1) * (1 - tx) + at(i + 1, j + 1) * tx) * ty;
  };
  if (!(rise > 0)) return shadow;
  parallel_rows(h, [&](int ra, int rb) {
    for (int r = ra; r < rb; ++r) {
      for (int c = 0; c < w; ++c) {
        if (std::isnan(z.at(c, r))) continue;
        const double z0 = z.at(c, r) * p.z;
        const int max_steps = int(std::min(1e6, std::ceil((zmax * p.z - z0) / rise)));
        for (int t = 1; t <= max_steps; ++t) {
          bool inside = true;
          const double zt = sample(c + 0.5 + t * sx, r + 0.5 + t * sy, inside) * p.z;
          if (!inside) break;
          if (zt > z0 + t * rise) {
            shadow.at(c, r) = 1;
            break;
          }
        }
      }
    }
  });
  return shadow;
}

}  // namespace voxel::ingest_detail
