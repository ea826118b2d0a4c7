#pragma once
// Image error measures used against `reference`: mean absolute RGB error (0..255, over every
// channel of every pixel) and PSNR in dB (peak 255).
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "voxel/core/image.hpp"

namespace voxel::test {

inline double mean_abs_error(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / double(a.rgb.size());
}

inline double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    double d = double(a.rgb[i]) - double(b.rgb[i]);
    se += d * d;
  }
  double mse = se / double(a.rgb.size());
  return mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
}

inline bool same_color(const std::uint8_t* p, Rgb c, int tolerance = 0) {
  return std::abs(p[0] - c.r) <= tolerance && std::abs(p[1] - c.g) <= tolerance && std::abs(p[2] - c.b) <= tolerance;
}

}  // namespace voxel::test
