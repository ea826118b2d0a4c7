#include "periodic.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace voxel::ingest_detail {

namespace {

// One 1-D line of n samples read/written through accessors. The line is seen as a circle with a
// jump J in value and a mismatch in slope at the wrap (between n-1 and 0). A correction that is
// odd about the wrap removes both: value part (e/2) * phi(t) with phi the quintic smootherstep
// complement (phi(0) = 1, phi' = phi'' = 0 at both ends, so the correction is flat at the seam
// and joins the untouched interior with continuous slope and curvature), and slope part
// a * band * psi(t), psi(t) = t (1 - t)^3 (psi(0) = 0, psi'(0) = 1, psi(1) = psi'(1) = 0).
// t = k / band on the left (k = 0 at column 0) and t = m / band on the right (m = 0 at n - 1).
void blend_line(int n, int band, const std::function<double(int)>& get, const std::function<void(int, double)>& set) {
  if (n < 4) return;
  band = std::max(2, std::min(band, n / 2));
  const double s_left = get(1) - get(0), s_right = get(n - 1) - get(n - 2);
  const double target_step = 0.5 * (s_left + s_right);   // the step the seam should have
  const double e = (get(0) - get(n - 1)) - target_step;  // value excess to remove at the seam
  const double a = 0.5 * (s_right - s_left);              // slope change on both sides
  auto phi = [](double t) { return 1.0 - t * t * t * (t * (t * 6 - 15) + 10); };
  auto psi = [](double t) { return t * (1 - t) * (1 - t) * (1 - t); };
  for (int k = 0; k < band; ++k) {
    const double t = double(k) / band;
    set(k, get(k) - 0.5 * e * phi(t) + a * band * psi(t));
    set(n - 1 - k, get(n - 1 - k) + 0.5 * e * phi(t) + a * band * psi(t));
  }
}

}  // namespace

int periodic_band(int width, int height) {
  const int b = std::max(4, std::min(width, height) / 4);
  return std::min(b, std::min(width, height) / 2);
}

void make_periodic(Raster<float>& z, int band) {
  for (int r = 0; r < z.height; ++r)
    blend_line(z.width, band, [&](int i) { return double(z.at(i, r)); }, [&](int i, double v) { z.at(i, r) = float(v); });
  for (int c = 0; c < z.width; ++c)
    blend_line(z.height, band, [&](int j) { return double(z.at(c, j)); }, [&](int j, double v) { z.at(c, j) = float(v); });
}

void make_periodic(RgbRaster& img, int band) {
  for (int ch = 0; ch < 3; ++ch) {
    Raster<float> plane(img.width, img.height);
    for (int r = 0; r < img.height; ++r)
      for (int c = 0; c < img.width; ++c) plane.at(c, r) = img.px(c, r)[ch];
    make_periodic(plane, band);
    for (int r = 0; r < img.height; ++r)
      for (int c = 0; c < img.width; ++c)
        img.px(c, r)[ch] = std::uint8_t(std::clamp(std::lround(plane.at(c, r)), 0L, 255L));
  }
}

}  // namespace voxel::ingest_detail
