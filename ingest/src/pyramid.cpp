#include "pyramid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace voxel::ingest_detail {

Raster<float> downsample(const Raster<float>& z, LodHeight mode) {
  Raster<float> out((z.width + 1) / 2, (z.height + 1) / 2);
  for (int r = 0; r < out.height; ++r) {
    const int r1 = std::min(2 * r + 1, z.height - 1);
    for (int c = 0; c < out.width; ++c) {
      const int c1 = std::min(2 * c + 1, z.width - 1);
      double sum = 0, mx = -1e300;
      int n = 0;
      for (int rr = 2 * r; rr <= r1; ++rr)
        for (int cc = 2 * c; cc <= c1; ++cc) {
          const float v = z.at(cc, rr);
          if (std::isnan(v)) continue;
          sum += v;
          mx = std::max(mx, double(v));
          ++n;
        }
      out.at(c, r) = n == 0 ? std::numeric_limits<float>::quiet_NaN() : float(mode == LodHeight::max ? mx : sum / n);
    }
  }
  return out;
}

RgbRaster downsample(const RgbRaster& img, const Raster<float>& z) {
  RgbRaster out((img.width + 1) / 2, (img.height + 1) / 2);
  for (int r = 0; r < out.height; ++r) {
    const int r1 = std::min(2 * r + 1, img.height - 1);
    for (int c = 0; c < out.width; ++c) {
      const int c1 = std::min(2 * c + 1, img.width - 1);
      int sum[3] = {0, 0, 0}, n = 0;
      for (int rr = 2 * r; rr <= r1; ++rr)
        for (int cc = 2 * c; cc <= c1; ++cc) {
          if (std::isnan(z.at(cc, rr))) continue;
          const std::uint8_t* p = img.px(cc, rr);
          for (int i = 0; i < 3; ++i) sum[i] += p[i];
          ++n;
        }
      std::uint8_t* o = out.px(c, r);
      for (int i = 0; i < 3; ++i) o[i] = n == 0 ? 0 : std::uint8_t((sum[i] + n / 2) / n);
    }
  }
  return out;
}

}  // namespace voxel::ingest_detail
