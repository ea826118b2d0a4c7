#include "periodic.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

namespace voxel::ingest_detail {

namespace {

// One 1-D line of n samples read/written through accessors; removes the wrap excess.
void blend_line(int n, int band, const std::function<double(int)>& get, const std::function<void(int, double)>& set) {
  if (n < 4) return;
  band = std::min(band, n / 2);
  const double jump = get(0) - get(n - 1);  // difference across the wrap
  const double inner = 0.5 * ((get(1) - get(0)) + (get(n - 1) - get(n - 2)));
  // After the correction the wrap difference should look like an interior step: -inner... but with
  // opposite orientation: going from n-1 to 0 the step should be ~ inner.
  const double excess = jump - inner;  // what to remove so that get(0) - get(n-1) == inner
  for (int k = 0; k < band; ++k) {
    const double w = 0.5 * (1.0 - double(k) / band);  // 0.5 at the edge down to 0 inside
    set(k, get(k) - excess * w);
    set(n - 1 - k, get(n - 1 - k) + excess * w);
  }
}

}  // namespace

int periodic_band(int width, int height) {
  const int b = std::max(4, std::min(width, height) / 16);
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
