#include "pyramid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "voxel/render/pyramid_rule.hpp"

namespace voxel::ingest_detail {

Raster<float> downsample(const Raster<float>& z, LodHeight mode) {
  Raster<float> out((z.width + 1) / 2, (z.height + 1) / 2);
  downsample_2x2(
      z.width, z.height, [&](std::size_t k) { return !std::isnan(z.v[k]); },
      [&](std::size_t c, const std::size_t* child, int n) {
        double sum = 0, mx = -1e300;
        for (int m = 0; m < n; ++m) {
          sum += z.v[child[m]];
          mx = std::max(mx, double(z.v[child[m]]));
        }
        out.v[c] = n == 0 ? std::numeric_limits<float>::quiet_NaN() : float(mode == LodHeight::max ? mx : sum / n);
      });
  return out;
}

RgbRaster downsample(const RgbRaster& img, const Raster<float>& z) {
  RgbRaster out((img.width + 1) / 2, (img.height + 1) / 2);
  downsample_2x2(
      img.width, img.height, [&](std::size_t k) { return !std::isnan(z.v[k]); },
      [&](std::size_t c, const std::size_t* child, int n) {
        int sum[3] = {0, 0, 0};
        for (int m = 0; m < n; ++m)
          for (int i = 0; i < 3; ++i) sum[i] += img.rgb[3 * child[m] + i];
        std::uint8_t* o = out.rgb.data() + 3 * c;
        for (int i = 0; i < 3; ++i) o[i] = n == 0 ? 0 : std::uint8_t((sum[i] + n / 2) / n);
      });
  return out;
}

}  // namespace voxel::ingest_detail
