#pragma once
// What the sweep and the reference march share: the render context and the writers that put
// samples into the image. A "strip" is a range of output columns owned by one thread; with n x n
// supersampling it holds n sample columns per output column and n sample rows per output row.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "level_view.hpp"
#include "voxel/core/image.hpp"
#include "voxel/render/render.hpp"

namespace voxel {

struct RenderContext {
  const PinnedView* terrain;
  const Camera* camera;
  const View* view;
  const Scene* scene;
  const Quality* quality;
  int n = 1;                      // samples per pixel side
  double cam_x = 0, cam_y = 0;    // camera position, wrapped into the map when periodic
  std::vector<Rgb> sky;           // sky colour per sample row (H * n)
  Rgb fog_color{};
  double inv_fog2 = 0;            // 1 / fog_distance^2, 0 without fog

  Rgb fogged(Rgb c, double d) const {
    if (inv_fog2 == 0) return c;
    const double a = 1.0 - std::exp(-d * d * inv_fog2);
    auto mix = [&](std::uint8_t x, std::uint8_t y) { return std::uint8_t(x + (y - x) * a + 0.5); };
    return {mix(c.r, fog_color.r), mix(c.g, fog_color.g), mix(c.b, fog_color.b)};
  }
};

// One sample per pixel: writes straight into the image (each pixel once).
class DirectWriter {
 public:
  DirectWriter(const RenderContext& cx, Image& image, DepthImage* depth) : cx_(cx), image_(image), depth_(depth) {}
  void put(int col, int row, Rgb c, double d) {
    c = cx_.fogged(c, d);
    std::uint8_t* p = image_.pixel(col, row);
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    if (depth_) depth_->depth[std::size_t(row) * depth_->width + col] = float(d);
  }
  // Rows [r0, r1) of a column in one colour at one depth: the classic span.
  void span(int col, int r0, int r1, Rgb c, double d) {
    c = cx_.fogged(c, d);
    const std::size_t stride = std::size_t(image_.width) * 3;
    std::uint8_t* p = image_.pixel(col, r0);
    for (int r = r0; r < r1; ++r, p += stride) {
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
    if (depth_)
      for (int r = r0; r < r1; ++r) depth_->depth[std::size_t(r) * depth_->width + col] = float(d);
  }
  // Rows [r0, r1) blending from colour a at parameter t0 towards b, t rising by dt a row; depth
  // likewise from d0 by dd a row. Fixed point 16.16 so that a pixel costs a few additions.
  void gradient_span(int col, int r0, int r1, Rgb a, Rgb b, double t0, double dt, double d0, double dd) {
    // Colours step the same way whether or not depth or fog is wanted, so that asking for depth
    // never changes the image.
    auto fixed = [](double v) { return std::int32_t(v * 65536.0); };
    std::int32_t cr = fixed(a.r + (b.r - a.r) * t0) + 32768, sr = fixed((b.r - a.r) * dt);
    std::int32_t cg = fixed(a.g + (b.g - a.g) * t0) + 32768, sg = fixed((b.g - a.g) * dt);
    std::int32_t cb = fixed(a.b + (b.b - a.b) * t0) + 32768, sb = fixed((b.b - a.b) * dt);
    auto clamp8 = [](std::int32_t v) { return std::uint8_t(std::clamp(v >> 16, 0, 255)); };
    if (cx_.inv_fog2 != 0 || depth_) {
      for (int r = r0; r < r1; ++r, cr += sr, cg += sg, cb += sb)
        put(col, r, Rgb{clamp8(cr), clamp8(cg), clamp8(cb)}, d0 + (r - r0) * dd);
      return;
    }
    const std::size_t stride = std::size_t(image_.width) * 3;
    std::uint8_t* p = image_.pixel(col, r0);
    for (int r = r0; r < r1; ++r, p += stride, cr += sr, cg += sg, cb += sb) {
      p[0] = clamp8(cr);
      p[1] = clamp8(cg);
      p[2] = clamp8(cb);
    }
  }
  void sky(int col, int row) {
    Rgb c = cx_.sky[row];
    std::uint8_t* p = image_.pixel(col, row);
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  void finish() {}

 private:
  const RenderContext& cx_;
  Image& image_;
  DepthImage* depth_;
};

// n x n samples per pixel: sums per pixel of the strip, averaged into the image at the end.
// Depth is the nearest sample's depth (sky only where every sample is sky).
class SupersampleWriter {
 public:
  SupersampleWriter(const RenderContext& cx, Image& image, DepthImage* depth, int c0, int c1)
      : cx_(cx), image_(image), depth_(depth), c0_(c0), c1_(c1), h_(image.height),
        sum_(std::size_t(c1 - c0) * h_ * 3, 0), near_(depth ? std::size_t(c1 - c0) * h_ : 0, INFINITY) {}
  void put(int col, int row, Rgb c, double d) {
    c = cx_.fogged(c, d);
    std::size_t k = index(col, row);
    sum_[3 * k] += c.r;
    sum_[3 * k + 1] += c.g;
    sum_[3 * k + 2] += c.b;
    if (depth_) near_[k] = std::min(near_[k], float(d));
  }
  void span(int col, int r0, int r1, Rgb c, double d) {
    for (int r = r0; r < r1; ++r) put(col, r, c, d);
  }
  void gradient_span(int col, int r0, int r1, Rgb a, Rgb b, double t0, double dt, double d0, double dd) {
    for (int r = r0; r < r1; ++r) {
      const double t = std::clamp(t0 + (r - r0) * dt, 0.0, 1.0);
      auto m = [&](std::uint8_t x, std::uint8_t y) { return std::uint8_t(x + (y - x) * t + 0.5); };
      put(col, r, Rgb{m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)}, d0 + (r - r0) * dd);
    }
  }
  void sky(int col, int row) {
    Rgb c = cx_.sky[row];
    std::size_t k = index(col, row);
    sum_[3 * k] += c.r;
    sum_[3 * k + 1] += c.g;
    sum_[3 * k + 2] += c.b;
  }
  void finish() {
    const std::uint32_t n2 = std::uint32_t(cx_.n * cx_.n), half = n2 / 2;
    for (int c = c0_; c < c1_; ++c)
      for (int r = 0; r < h_; ++r) {
        std::size_t k = std::size_t(c - c0_) * h_ + r;
        std::uint8_t* p = image_.pixel(c, r);
        for (int ch = 0; ch < 3; ++ch) p[ch] = std::uint8_t((sum_[3 * k + ch] + half) / n2);
        if (depth_) depth_->depth[std::size_t(r) * depth_->width + c] = near_[k];
      }
  }

 private:
  std::size_t index(int sample_col, int sample_row) const {
    return std::size_t(sample_col / cx_.n - c0_) * h_ + sample_row / cx_.n;
  }
  const RenderContext& cx_;
  Image& image_;
  DepthImage* depth_;
  int c0_, c1_, h_;
  std::vector<std::uint32_t> sum_;
  std::vector<float> near_;
};

// The classic front-to-back sweep over sample columns [s0, s1); returns depth steps taken.
std::uint64_t sweep_strip(const RenderContext& cx, int s0, int s1, DirectWriter& out);
std::uint64_t sweep_strip(const RenderContext& cx, int s0, int s1, SupersampleWriter& out);
// The exact image (reference): Lipschitz-safe march with Illinois false position, per sample column.
std::uint64_t reference_strip(const RenderContext& cx, int s0, int s1, double lipschitz, SupersampleWriter& out);
std::uint64_t reference_strip(const RenderContext& cx, int s0, int s1, double lipschitz, DirectWriter& out);

}  // namespace voxel
